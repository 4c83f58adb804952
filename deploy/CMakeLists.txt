# The DDS side of a deployed run: the episode driver's ports over DDS (the plant's side).
add_library(tdswitch_deploy dds_ports.cpp)
tdswitch_folder_includes(tdswitch_deploy deploy PUBLIC)
target_link_libraries(tdswitch_deploy PUBLIC tdswitch_runtime tdswitch_plant)
