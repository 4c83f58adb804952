# idl/tdswitch.idl with its outer module renamed (IN -> OUT, -P script): fastddsgen makes C++
# classes in the IDL's modules, and tdswitch::msg is also the namespace of the driver's own messages
# (messages/driver_messages.hpp: msg::EpisodeStart, msg::StepStatus, ...), which the controller
# protocol uses. The wire is unchanged: the node registers every type under its IDL name
# ("tdswitch::msg::AgentCommand", docs/protocol.md), whatever the C++ class is called.
file(READ ${IN} text)
string(REPLACE "module tdswitch {" "module tdswitch_wire {" text "${text}")
if(NOT text MATCHES "module tdswitch_wire {")
  message(FATAL_ERROR "wire_module.cmake: no 'module tdswitch {' in ${IN}")
endif()
file(WRITE ${OUT} "${text}")
