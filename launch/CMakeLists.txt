# A deployed run's nodes: their flags and setup (no DDS; the Fast DDS controller uses them too), and
# tdswitch-launch's supervision of the nodes, the one part of this floor with Cyclone DDS.
add_library(tdswitch_node_setup node_setup.cpp)
tdswitch_folder_includes(tdswitch_node_setup launch PUBLIC)
target_link_libraries(tdswitch_node_setup PUBLIC tdswitch_cli)

if(TARGET tdswitch_runtime)
  add_library(tdswitch_launch launcher.cpp)
  target_link_libraries(tdswitch_launch PUBLIC tdswitch_node_setup tdswitch_experiments tdswitch_runtime)
endif()
