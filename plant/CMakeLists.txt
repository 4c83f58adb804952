# Games, environment schedule, episode driver (Algorithm 1) and its ports. No DDS.
add_library(tdswitch_plant game.cpp hallway.cpp territory.cpp scripted_opponents.cpp environment.cpp episode_driver.cpp)
tdswitch_folder_includes(tdswitch_plant plant PUBLIC)
target_link_libraries(tdswitch_plant PUBLIC tdswitch_messages tdswitch_facl)
