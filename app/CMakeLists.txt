# In-process experiments, configuration, run outputs, evaluation.
add_library(tdswitch_app config.cpp run_output.cpp progress.cpp experiments.cpp evaluation.cpp cross_evaluation.cpp parallel_runs.cpp settings.cpp
  game_setup.cpp components.cpp calibration.cpp node_setup.cpp reproduce.cpp)
tdswitch_folder_includes(tdswitch_app app PUBLIC)
target_link_libraries(tdswitch_app
  PUBLIC tdswitch_plant tdswitch_controllers tdswitch_switch nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt)

# The FLL (fuzzylite) writer: text only, no fuzzylite dependency.
add_library(tdswitch_fll_export fll_export.cpp)
tdswitch_folder_includes(tdswitch_fll_export app PUBLIC)
target_link_libraries(tdswitch_fll_export PUBLIC tdswitch_facl)

# The command-line layer of every executable: shared options, config assembly, run_tool (exit codes).
add_library(tdswitch_cli cli.cpp)
tdswitch_folder_includes(tdswitch_cli app PUBLIC)
target_link_libraries(tdswitch_cli PUBLIC tdswitch_app CLI11::CLI11)

# tdswitch-launch's supervision of the nodes (it joins the run as a participant: DDS).
if(TARGET tdswitch_runtime)
  add_library(tdswitch_launcher launcher.cpp)
  tdswitch_folder_includes(tdswitch_launcher app PUBLIC)
  target_link_libraries(tdswitch_launcher PUBLIC tdswitch_cli tdswitch_runtime)
endif()
