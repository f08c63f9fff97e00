# The Python module `gdrag` (pybind11 and NumPy from Debian), built when both are found.
pybind11_add_module(gdrag_python gdrag_module.cpp)
set_target_properties(gdrag_python PROPERTIES OUTPUT_NAME gdrag
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(gdrag_python PRIVATE gdrag_analysis gdrag_imu gdrag_cg gdrag_scenario)
install(TARGETS gdrag_python LIBRARY DESTINATION ${GDRAG_PYTHON_INSTALL_DIR})
