# The learning switch (HLP). No DDS.
add_library(tdswitch_switch learning_switch.cpp change_detectors.cpp)
target_link_libraries(tdswitch_switch PUBLIC tdswitch_facl)

# The deployed switch node (DDS).
if(TARGET tdswitch_runtime)
  add_executable(tdswitch-switch switch_main.cpp)
  target_link_libraries(tdswitch-switch PRIVATE tdswitch_dds_ports tdswitch_app CLI11::CLI11)
endif()
