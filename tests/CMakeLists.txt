# One test executable per part; folders mirror src/gdrag.
foreach(part core io dem parallel scenario analysis campaign calibration cg imu vision chain cli fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
if(GDRAG_PYTHON)
  add_subdirectory(python)
endif()
