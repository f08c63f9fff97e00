gdrag_add_part(parallel
  SOURCES communicator.cpp
  DEPENDS gdrag_core)
# MPI stays inside communicator.cpp: the header names no MPI type.
if(GDRAG_MPI)
  target_link_libraries(gdrag_parallel PRIVATE MPI::MPI_CXX)
  target_compile_definitions(gdrag_parallel PRIVATE GDRAG_WITH_MPI)
endif()
