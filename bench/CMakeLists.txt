# Benchmarks: Google Benchmark of the FACL hot path (run build/bin/facl_bench).
add_executable(facl_bench facl_bench.cpp)
target_link_libraries(facl_bench PRIVATE tdswitch_controllers benchmark::benchmark)
if(TARGET fuzzylite::fuzzylite)
  # BM_FuzzyliteInference: the same system in fuzzylite, exported by the FLL writer.
  target_compile_definitions(facl_bench PRIVATE TDSWITCH_BENCH_FUZZYLITE=1)
  target_link_libraries(facl_bench PRIVATE tdswitch_fll_export fuzzylite::fuzzylite)
endif()

# Lockstep exchange time against the number of agents (build/bin/lockstep_scaling; bench/run_bench.py).
add_executable(lockstep_scaling lockstep_scaling.cpp)
target_link_libraries(lockstep_scaling PRIVATE tdswitch_runtime tdswitch_idl)

# The bench's smoke run (issue 23): `run_bench.py --quick` prints the ratios to the baselines of
# the same run (fuzzylite, ddsperf, cyclictest) and fails when one is missing. It times nothing
# itself: the figures are printed, not judged. Real-time runs inside: alone on the machine.
if(TDSWITCH_BUILD_TESTS AND TDSWITCH_WITH_DDS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME bench.quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_bench.py --quick --build ${CMAKE_BINARY_DIR}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/quick_results.json)
  set_tests_properties(bench.quick PROPERTIES LABELS "bench" RUN_SERIAL TRUE TIMEOUT 420)
endif()
