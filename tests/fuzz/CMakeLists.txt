# The readers of outside data under fuzzing. The entry points (fuzz_targets.cpp) serve both the
# default suite's regression test and, with GDRAG_BUILD_FUZZERS (the `fuzz` preset: clang,
# -fsanitize=fuzzer,address,undefined), one libFuzzer executable per target.
add_library(gdrag_fuzz_targets STATIC fuzz_targets.cpp)
target_include_directories(gdrag_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(gdrag_fuzz_targets PUBLIC gdrag_scenario gdrag_imu gdrag_io)

if(GDRAG_BUILD_TESTS)
  gdrag_add_test(fuzz SOURCES regressions_test.cpp DEPENDS gdrag_fuzz_targets)
endif()

if(GDRAG_BUILD_FUZZERS)
  foreach(target config trajectory metawear packing snapshot checkpoint)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE GDRAG_FUZZ_TARGET=${target})
    target_link_libraries(fuzz_${target} PRIVATE gdrag_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
