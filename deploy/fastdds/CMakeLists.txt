# tdswitch-controller-fastdds's transport: the controller protocol (tdswitch_deploy_protocol, no DDS)
# over eProsima Fast DDS 2.9, with types that fastddsgen generates from the same idl/tdswitch.idl.
# Skipped, with a message, where Fast DDS or fastddsgen is absent; nothing else needs it.
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
find_program(TDSWITCH_FASTDDSGEN fastddsgen)
if(NOT fastrtps_FOUND OR NOT fastcdr_FOUND OR NOT TDSWITCH_FASTDDSGEN)
  message(STATUS "tdswitch: Fast DDS (libfastrtps-dev) or fastddsgen not found: tdswitch-controller-fastdds is not built")
  return()
endif()

# fastddsgen names its output after the IDL (tdswitch.h, like idlc's): it lives under
# gen/fastdds_types/ and only this target sees it, included as "fastdds_types/tdswitchPubSubTypes.h".
# Without -typeobject: Fast DDS 2.9 then matches on type names only, not on Cyclone's type hashes.
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen/fastdds_types)
set(idl ${PROJECT_SOURCE_DIR}/idl/tdswitch.idl)
set(generated ${gen}/tdswitch.cxx ${gen}/tdswitchPubSubTypes.cxx)
# The outer module is renamed to tdswitch_wire for C++ only (wire_module.cmake says why).
set(wire_idl ${CMAKE_CURRENT_BINARY_DIR}/gen/idl/tdswitch.idl)
add_custom_command(OUTPUT ${generated} ${gen}/tdswitch.h ${gen}/tdswitchPubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen} ${CMAKE_CURRENT_BINARY_DIR}/gen/idl
  COMMAND ${CMAKE_COMMAND} -DIN=${idl} -DOUT=${wire_idl} -P ${CMAKE_CURRENT_SOURCE_DIR}/wire_module.cmake
  COMMAND ${TDSWITCH_FASTDDSGEN} -replace -d ${gen} ${wire_idl}
  DEPENDS ${idl} ${CMAKE_CURRENT_SOURCE_DIR}/wire_module.cmake
  COMMENT "fastddsgen idl/tdswitch.idl")

add_library(tdswitch_deploy_fastdds fastdds_controller_node.cpp fastdds_qos.cpp ${generated})
# Generated code: its own warnings are not ours.
set_source_files_properties(${generated} PROPERTIES COMPILE_OPTIONS "-w")
tdswitch_folder_includes(tdswitch_deploy_fastdds deploy PUBLIC)
target_include_directories(tdswitch_deploy_fastdds PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(tdswitch_deploy_fastdds PUBLIC tdswitch_deploy_protocol tdswitch_stop_signal tdswitch_topic_table fastrtps PRIVATE fastcdr)
