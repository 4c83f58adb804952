# The git commit of the sources, written at every build (cmake/source_commit.cmake).
set(TDSWITCH_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/source_commit.cpp)
add_custom_target(tdswitch_source_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${TDSWITCH_COMMIT_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/source_commit.cmake
  BYPRODUCTS ${TDSWITCH_COMMIT_CPP}
  COMMENT "source commit")

# The YAML files of app/configs, compiled in (app/embedded_configs.hpp).
file(GLOB TDSWITCH_CONFIG_YAMLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/configs/*.yaml)
set(TDSWITCH_CONFIGS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_configs_text.cpp)
add_custom_command(OUTPUT ${TDSWITCH_CONFIGS_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/configs -DOUT=${TDSWITCH_CONFIGS_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_configs.cmake
  DEPENDS ${TDSWITCH_CONFIG_YAMLS} ${PROJECT_SOURCE_DIR}/cmake/embed_configs.cmake
  COMMENT "embedded app/configs")

# In-process experiments, configuration, run outputs, evaluation.
add_library(tdswitch_app ${TDSWITCH_COMMIT_CPP} ${TDSWITCH_CONFIGS_CPP} embedded_configs.cpp config.cpp run_output.cpp progress.cpp experiments.cpp evaluation.cpp cross_evaluation.cpp parallel_runs.cpp settings.cpp
  game_setup.cpp components.cpp calibration.cpp checkpoints.cpp node_setup.cpp reproduce.cpp segment_judgement.cpp)
tdswitch_folder_includes(tdswitch_app app PUBLIC)
add_dependencies(tdswitch_app tdswitch_source_commit)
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
