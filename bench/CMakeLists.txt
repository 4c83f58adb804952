# Benchmarks: Google Benchmark of the FACL hot path (run build/bin/facl_bench).
add_executable(facl_bench facl_bench.cpp)
target_link_libraries(facl_bench PRIVATE tdswitch_controllers benchmark::benchmark)
