# The Python module's tests (pytest from Debian), one ctest entry in the default suite.
add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
         ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python PROPERTIES LABELS python
  ENVIRONMENT
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GDRAG_SOURCE_DIR=${PROJECT_SOURCE_DIR};GDRAG_BINARY=$<TARGET_FILE:gdrag>")
