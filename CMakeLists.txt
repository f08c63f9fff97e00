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
option(GDRAG_WITH_MPI "Run one simulation over MPI ranks (auto: when MPI is found)" ON)
option(GDRAG_BUILD_FUZZERS "Build the libFuzzer targets (clang; the `fuzz` preset)" OFF)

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

if(GDRAG_WITH_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(GDRAG_MPI ON)
    message(STATUS "MPI: ${MPI_CXX_LIBRARY_VERSION_STRING}")
  else()
    message(STATUS "MPI not found: one process per run (apt install libopenmpi-dev openmpi-bin)")
  endif()
endif()

option(GDRAG_WITH_PYTHON "Build the Python module (auto: when pybind11 and NumPy are found)" ON)
if(GDRAG_WITH_PYTHON)
  # Debian's pybind11 and NumPy belong to the system's interpreter; a pyenv or venv python3 that
  # comes first on PATH lacks them, so the system's is preferred unless one is named.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(GDRAG_PYTHON ON)
    set(GDRAG_PYTHON_INSTALL_DIR
        "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
        CACHE STRING "Where `cmake --install` puts the Python module, under the prefix")
    # Said here and by `gdrag version`: the module runs only in this interpreter, or in a venv
    # made from it with --system-site-packages (its NumPy is Debian's).
    set(GDRAG_PYTHON_MODULE
        "for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, NumPy ${Python3_NumPy_VERSION})")
    string(APPEND GDRAG_PYTHON_MODULE ", in ${CMAKE_BINARY_DIR}/python")
    message(STATUS "Python module gdrag: ${GDRAG_PYTHON_MODULE}")
  else()
    message(STATUS "pybind11 or NumPy not found: no Python module (apt install pybind11-dev "
                   "python3-numpy python3-pytest)")
  endif()
endif()
if(NOT GDRAG_PYTHON)
  set(GDRAG_PYTHON_MODULE "not built")
endif()
string(REPLACE "\\" "\\\\" GDRAG_PYTHON_MODULE_LITERAL "${GDRAG_PYTHON_MODULE}")
string(REPLACE "\"" "\\\"" GDRAG_PYTHON_MODULE_LITERAL "${GDRAG_PYTHON_MODULE_LITERAL}")

add_compile_options(-Wall -Wextra -Wpedantic)
# UBSan's object-size, alignment and null checks make Eigen's small functions too big for the
# inliner, and the sanitized suite (the `asan` preset) then ran about a hundred times slower than
# Release; forcing Eigen's inlining keeps every check.
# GDRAG_SANITIZED lets the longest end-to-end tests run a smaller case there.
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  add_compile_definitions("EIGEN_STRONG_INLINE=inline __attribute__((always_inline))"
                          GDRAG_SANITIZED)
endif()

include(cmake/gdrag_part.cmake)

configure_file(src/gdrag/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/gdrag/core/version.hpp @ONLY)

add_subdirectory(src/gdrag)
if(GDRAG_PYTHON)
  add_subdirectory(src/python)
endif()

if(GDRAG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
elseif(GDRAG_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(GDRAG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
