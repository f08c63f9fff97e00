add_executable(bench_cg bench_cg.cpp)
target_include_directories(bench_cg PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_cg PRIVATE gdrag_cg benchmark::benchmark)
