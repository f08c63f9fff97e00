# Google Benchmark kernels (one executable per part). Whole-run throughput is `gdrag bench`.
foreach(part dem cg)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
