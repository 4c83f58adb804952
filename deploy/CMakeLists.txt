# The DDS side of a deployed run: the episode driver's ports over DDS (the plant's side) and the
# node classes of tdswitch-plant, -controller and -switch (configure / run / shutdown).
add_library(tdswitch_deploy endpoint_audit.cpp dds_ports.cpp driver_fiber.cpp sender_gate.cpp controller_node.cpp switch_node.cpp plant_node.cpp plant_summary.cpp)
tdswitch_folder_includes(tdswitch_deploy deploy PUBLIC)
target_link_libraries(tdswitch_deploy PUBLIC tdswitch_deploy_protocol tdswitch_runtime tdswitch_plant tdswitch_switch
                                      nlohmann_json::nlohmann_json Boost::context)

# The protocols of the nodes as plain classes, without DDS (unit-tested so): what a controller
# answers, what a switch waits for, what the plant takes.
add_library(tdswitch_deploy_protocol controller_protocol.cpp report_aggregator.cpp plant_checks.cpp)
tdswitch_folder_includes(tdswitch_deploy_protocol deploy PUBLIC)
target_link_libraries(tdswitch_deploy_protocol PUBLIC tdswitch_controllers tdswitch_messages tdswitch_facl
                                               nlohmann_json::nlohmann_json)

# The same controller protocol over eProsima Fast DDS (tdswitch-controller-fastdds), if present.
add_subdirectory(fastdds)
