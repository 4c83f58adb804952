# Fuzz targets (docs/fuzzing.md): one LLVMFuzzerTestOneInput per target, in tests/<folder>/<unit>_fuzz.cpp
# (held to its folder's include edges), with a seed corpus in tests/fuzz/corpus/<target>/.
#   TDSWITCH_FUZZ=ON (clang): the libFuzzer executables, build-fuzz/fuzz/<target> (bench/fuzz.sh runs them).
#   otherwise (the ordinary build): <target>_replay, which runs the function once over each file of the
#   committed corpus, registered as the ctest test fuzz.<target> (label fuzz, seconds).
function(tdswitch_fuzz_target name source)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  if(TDSWITCH_FUZZ)
    set(exe ${name})
    add_executable(${exe} ${PROJECT_SOURCE_DIR}/tests/${source})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  else()
    set(exe ${name}_replay)
    add_executable(${exe} ${PROJECT_SOURCE_DIR}/tests/${source} replay_main.cpp)
    set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME fuzz.${name} COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 60)
  endif()
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${exe} PRIVATE ${ARG_LINKS})
endfunction()

tdswitch_fuzz_target(config_yaml assembly/config_yaml_fuzz.cpp LINKS tdswitch_assembly)
tdswitch_fuzz_target(config_set assembly/config_set_fuzz.cpp LINKS tdswitch_assembly)
tdswitch_fuzz_target(policy_file facl/policy_file_fuzz.cpp LINKS tdswitch_facl)
# The deployed nodes' protocols without DDS (deploy/ is configured only with TDSWITCH_WITH_DDS): the
# controller's, the switch's, and the plant's checks of the samples it takes.
if(TARGET tdswitch_deploy_protocol)
  tdswitch_fuzz_target(controller_protocol deploy/controller_protocol_fuzz.cpp LINKS tdswitch_deploy_protocol)
  tdswitch_fuzz_target(report_aggregator deploy/report_aggregator_fuzz.cpp LINKS tdswitch_deploy_protocol)
  tdswitch_fuzz_target(plant_checks deploy/plant_checks_fuzz.cpp LINKS tdswitch_deploy_protocol)
endif()
