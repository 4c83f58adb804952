# Games, environment schedule, episode driver (Algorithm 1) and its ports. No DDS.
add_library(tdswitch_plant game.cpp hallway.cpp territory.cpp scripted_opponents.cpp environment.cpp episode_driver.cpp)
target_link_libraries(tdswitch_plant PUBLIC tdswitch_facl)

# The deployed plant node (DDS).
if(TARGET tdswitch_runtime)
  add_executable(tdswitch-plant plant_main.cpp)
  target_link_libraries(tdswitch-plant PRIVATE tdswitch_dds_ports tdswitch_app CLI11::CLI11 nlohmann_json::nlohmann_json)
endif()
