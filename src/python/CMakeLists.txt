# The Python package `gdrag` (pybind11 and NumPy from Debian), built when both are found: the
# extension `gdrag._gdrag` and an __init__.py that checks the interpreter first, so that one
# without the build's NumPy is told which interpreter to use instead of failing on NumPy.
pybind11_add_module(gdrag_python gdrag_module.cpp)
set_target_properties(gdrag_python PROPERTIES OUTPUT_NAME _gdrag
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/gdrag)
target_link_libraries(gdrag_python PRIVATE gdrag_analysis gdrag_imu gdrag_cg gdrag_scenario)
configure_file(gdrag/__init__.py.in ${CMAKE_BINARY_DIR}/python/gdrag/__init__.py @ONLY)
install(TARGETS gdrag_python LIBRARY DESTINATION ${GDRAG_PYTHON_INSTALL_DIR}/gdrag)
install(FILES ${CMAKE_BINARY_DIR}/python/gdrag/__init__.py
        DESTINATION ${GDRAG_PYTHON_INSTALL_DIR}/gdrag)
