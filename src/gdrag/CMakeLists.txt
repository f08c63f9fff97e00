# Parts in dependency order; each is one static library (see cmake/gdrag_part.cmake).
foreach(part core io parallel dem scenario analysis campaign calibration cg imu vision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
add_subdirectory(cli)
