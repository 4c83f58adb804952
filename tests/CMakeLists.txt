# Unit tests: one executable per unit, named after it (tests/<folder>/<unit>_test.cpp). Every test
# is labelled "unit" and must finish well within its 60 s timeout (the whole suite takes seconds).
include(GoogleTest)

function(tdswitch_unit_test source)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  # Test binaries stay out of build/bin, which holds what users run.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock tdswitch_facl tdswitch_plant
                                        tdswitch_controllers tdswitch_switch)
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 30
    PROPERTIES LABELS unit TIMEOUT 60)
endfunction()

tdswitch_unit_test(facl/fuzzy_partition_test.cpp)
tdswitch_unit_test(facl/rule_base_test.cpp)
tdswitch_unit_test(facl/actor_critic_test.cpp)
tdswitch_unit_test(facl/td_stats_test.cpp)
tdswitch_unit_test(facl/policy_file_test.cpp)
tdswitch_unit_test(facl/random_test.cpp)
tdswitch_unit_test(facl/normal_test.cpp)
tdswitch_unit_test(plant/hallway_test.cpp)
tdswitch_unit_test(plant/environment_test.cpp)
tdswitch_unit_test(controllers/llp_agent_test.cpp)
tdswitch_unit_test(switch/learning_switch_test.cpp)
tdswitch_unit_test(switch/baseline_switches_test.cpp)
tdswitch_unit_test(switch/team_test.cpp)

# CLI tests: whole runs of the tdswitch command (bash scripts, each with its own temporary folder and
# a timeout on every command).
function(tdswitch_cli_test name timeout)
  add_test(NAME cli.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${name}_test.sh)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT ${timeout}
                       ENVIRONMENT "TDSWITCH=$<TARGET_FILE:tdswitch>")
endfunction()

tdswitch_cli_test(bad_input 120)
tdswitch_cli_test(determinism 300)
tdswitch_cli_test(learning 300)
tdswitch_cli_test(switch_modes 300)
tdswitch_cli_test(switch_reaction 300)
tdswitch_unit_test(plant/territory_test.cpp)
tdswitch_unit_test(plant/scripted_opponents_test.cpp)
