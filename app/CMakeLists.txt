# In-process experiments, configuration, run outputs; the `tdswitch` command.
add_library(tdswitch_app config.cpp run_output.cpp progress.cpp experiments.cpp evaluation.cpp cross_evaluation.cpp game_setup.cpp components.cpp calibration.cpp)
target_link_libraries(tdswitch_app
  PUBLIC tdswitch_plant tdswitch_controllers tdswitch_switch nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt)

# The FLL (fuzzylite) writer: text only, no fuzzylite dependency.
add_library(tdswitch_fll_export fll_export.cpp)
target_link_libraries(tdswitch_fll_export PUBLIC tdswitch_facl)

add_executable(tdswitch tdswitch_main.cpp)
target_link_libraries(tdswitch PRIVATE tdswitch_app tdswitch_fll_export CLI11::CLI11 fmt::fmt)
