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
