cmake_minimum_required(VERSION 3.25)
project(gdrag VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Projectile impacts into granular media at any gravity: DEM, experiment processing, drag-law analysis")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GDRAG_BUILD_TESTS "Build the test suite" ON)
option(GDRAG_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(GDRAG_WITH_OPENCV "Build camera tracking with OpenCV (auto: when found)" ON)

# Every dependency comes from Debian's packages (see README: one apt-get line).
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
if(GDRAG_WITH_OPENCV)
  find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs videoio)
  if(NOT OpenCV_FOUND)
    message(STATUS "OpenCV not found: `gdrag track` will explain how to install it")
  endif()
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

include(cmake/gdrag_part.cmake)

configure_file(src/gdrag/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/gdrag/core/version.hpp @ONLY)

add_subdirectory(src/gdrag)

if(GDRAG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(GDRAG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
