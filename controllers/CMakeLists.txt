# The lower-level policy (LLP) agent. No DDS.
add_library(tdswitch_controllers llp_agent.cpp)
target_link_libraries(tdswitch_controllers PUBLIC tdswitch_facl tdswitch_plant)

# The deployed controller node (DDS).
if(TARGET tdswitch_runtime)
  add_executable(tdswitch-controller controller_main.cpp)
  target_link_libraries(tdswitch-controller PRIVATE tdswitch_dds_ports tdswitch_app CLI11::CLI11)
endif()
