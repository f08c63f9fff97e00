add_executable(bench_dem dem_bench.cpp)
target_link_libraries(bench_dem PRIVATE gdrag_dem benchmark::benchmark)
