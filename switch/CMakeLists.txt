# The learning switch (HLP). No DDS.
add_library(tdswitch_switch learning_switch.cpp change_detectors.cpp switch_modes.cpp)
tdswitch_folder_includes(tdswitch_switch switch PUBLIC)
target_link_libraries(tdswitch_switch PUBLIC tdswitch_facl)
