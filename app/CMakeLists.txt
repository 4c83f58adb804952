# In-process experiments, configuration, run outputs; the `tdswitch` command.
add_library(tdswitch_app config.cpp run_output.cpp progress.cpp experiments.cpp evaluation.cpp game_setup.cpp components.cpp)
target_link_libraries(tdswitch_app
  PUBLIC tdswitch_plant tdswitch_controllers tdswitch_switch nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt)

add_executable(tdswitch tdswitch_main.cpp)
target_link_libraries(tdswitch PRIVATE tdswitch_app CLI11::CLI11 fmt::fmt)
