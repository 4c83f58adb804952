# The lower-level policy (LLP) agent. No DDS.
add_library(tdswitch_controllers llp_agent.cpp)
target_link_libraries(tdswitch_controllers PUBLIC tdswitch_facl tdswitch_plant)
