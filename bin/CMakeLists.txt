# Every executable's main: parse, wire, run (the logic lives in the libraries below).
add_executable(tdswitch tdswitch_main.cpp)
target_link_libraries(tdswitch PRIVATE tdswitch_commands tdswitch_stop_signal)

if(TARGET tdswitch_deploy)
  add_executable(tdswitch-plant plant_main.cpp)
  target_link_libraries(tdswitch-plant PRIVATE tdswitch_plant_app)
  add_executable(tdswitch-controller controller_main.cpp)
  target_link_libraries(tdswitch-controller PRIVATE tdswitch_node_apps tdswitch_deploy)
  add_executable(tdswitch-switch switch_main.cpp)
  target_link_libraries(tdswitch-switch PRIVATE tdswitch_node_apps tdswitch_deploy)
  # tdswitch-launch: starts a deployed run's nodes as child processes (also trains the prerequisites
  # in-process, hence tdswitch_experiments).
  add_executable(tdswitch-launch launch_main.cpp)
  target_link_libraries(tdswitch-launch PRIVATE tdswitch_launch)
  add_dependencies(tdswitch-launch tdswitch-plant tdswitch-controller tdswitch-switch)
endif()
# The same controller over Fast DDS (deploy/fastdds), where Fast DDS is installed: no Cyclone in it.
if(TARGET tdswitch_deploy_fastdds)
  add_executable(tdswitch-controller-fastdds controller_fastdds_main.cpp)
  target_link_libraries(tdswitch-controller-fastdds PRIVATE tdswitch_deploy_fastdds tdswitch_node_apps tdswitch_stop_signal)
endif()
if(TARGET tdswitch_monitor)
  add_executable(tdswitch-monitor monitor_main.cpp)
  target_link_libraries(tdswitch-monitor PRIVATE tdswitch_monitor tdswitch_cli)
endif()
# tdswitch-certs DIR: the CA, identities, governance and permissions of a secure run (openssl; a
# shell script, copied next to the executables).
configure_file(tdswitch-certs.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch-certs COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
