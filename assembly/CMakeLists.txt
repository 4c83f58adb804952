# The git commit of the sources, written at every build (cmake/source_commit.cmake).
set(TDSWITCH_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/source_commit.cpp)
# The version and commit of the Python tools and tdswitch-certs (beside them in bin/).
set(TDSWITCH_VERSION_PY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tdswitch_version.py)
add_custom_target(tdswitch_source_commit ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${TDSWITCH_COMMIT_CPP} -DPY=${TDSWITCH_VERSION_PY}
          -DPY_TEMPLATE=${PROJECT_SOURCE_DIR}/tools/tdswitch_version.py.in
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/source_commit.cmake
  BYPRODUCTS ${TDSWITCH_COMMIT_CPP} ${TDSWITCH_VERSION_PY}
  COMMENT "source commit")

# The YAML files of configs/, compiled in (assembly/embedded_configs.hpp).
set(TDSWITCH_CONFIG_DIR ${PROJECT_SOURCE_DIR}/configs)
file(GLOB TDSWITCH_CONFIG_YAMLS CONFIGURE_DEPENDS ${TDSWITCH_CONFIG_DIR}/*.yaml)
set(TDSWITCH_CONFIGS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_configs_text.cpp)
add_custom_command(OUTPUT ${TDSWITCH_CONFIGS_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${TDSWITCH_CONFIG_DIR} -DOUT=${TDSWITCH_CONFIGS_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_configs.cmake
  DEPENDS ${TDSWITCH_CONFIG_YAMLS} ${PROJECT_SOURCE_DIR}/cmake/embed_configs.cmake
  COMMENT "embedded configs")

# The configuration and what it assembles: settings, the game, the agents' and switches' components.
add_library(tdswitch_assembly ${TDSWITCH_COMMIT_CPP} ${TDSWITCH_CONFIGS_CPP} embedded_configs.cpp config.cpp
  key_visitors.cpp parameters.cpp removed_keys.cpp settings.cpp game_setup.cpp components.cpp)
tdswitch_folder_includes(tdswitch_assembly assembly PUBLIC)
add_dependencies(tdswitch_assembly tdswitch_source_commit)
target_link_libraries(tdswitch_assembly
  PUBLIC tdswitch_plant tdswitch_controllers tdswitch_switch nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt)

# The command-line layer of every executable: shared options, config assembly, run_tool (exit codes).
add_library(tdswitch_cli cli.cpp)
target_link_libraries(tdswitch_cli PUBLIC tdswitch_assembly tdswitch_facl CLI11::CLI11)
