# A deployed run's nodes: their flags and setup (no DDS; the Fast DDS controller uses them too), the
# role applications of tdswitch-plant, -controller and -switch, and tdswitch-launch's supervision
# of the nodes.
add_library(tdswitch_node_setup node_setup.cpp)
tdswitch_folder_includes(tdswitch_node_setup launch PUBLIC)
target_link_libraries(tdswitch_node_setup PUBLIC tdswitch_cli tdswitch_cpu)

if(TARGET tdswitch_deploy_protocol)
  # The controller's and the switch's applications: no DDS (their node comes from a factory).
  add_library(tdswitch_node_apps node_app.cpp controller_app.cpp switch_app.cpp)
  target_link_libraries(tdswitch_node_apps PUBLIC tdswitch_node_setup tdswitch_experiments tdswitch_deploy_protocol)
endif()

# The supervision of child processes and their status files: no DDS, no configuration.
add_library(tdswitch_launch_supervisor launch_supervisor.cpp launch_status.cpp)
tdswitch_folder_includes(tdswitch_launch_supervisor launch PUBLIC)
target_link_libraries(tdswitch_launch_supervisor PUBLIC nlohmann_json::nlohmann_json)

if(TARGET tdswitch_runtime)
  add_library(tdswitch_plant_app plant_app.cpp)
  target_link_libraries(tdswitch_plant_app PUBLIC tdswitch_node_setup tdswitch_experiments tdswitch_deploy)
  add_library(tdswitch_launch launcher.cpp launch_plan.cpp launch_watch.cpp)
  target_link_libraries(tdswitch_launch PUBLIC tdswitch_node_setup tdswitch_launch_supervisor tdswitch_experiments
                                               tdswitch_runtime)
endif()
