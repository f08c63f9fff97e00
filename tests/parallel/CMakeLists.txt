# The engine over MPI ranks: one executable, run by mpiexec on 1, 2 and 3 ranks (more ranks
# than cores here: oversubscribed, which Open MPI allows by these variables, as it allows root).
# A waiting rank polls for its messages, so ranks that share the cores with other work crawl: a
# small impact on 3 ranks over 2 cores took 6.7 s alone and 72 s beside a 2-thread run. Each of
# these tests therefore claims the cores of its ranks, and ctest runs nothing beside it.
if(NOT GDRAG_MPI)
  return()
endif()
add_executable(test_parallel decomposition_test.cpp)
target_include_directories(test_parallel PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_parallel PRIVATE gdrag_scenario GTest::gtest)
foreach(ranks 1 2 3)
  add_test(NAME parallel.ranks${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:test_parallel> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(parallel.ranks${ranks} PROPERTIES
    LABELS parallel TIMEOUT 300 PROCESSORS ${ranks}
    ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_btl=self,tcp")
endforeach()

# The commands under mpiexec, from the outside (each test starts mpiexec itself).
gdrag_add_test(parallel_commands
  SOURCES run_command_test.cpp impact_command_test.cpp
  DEPENDS gdrag_scenario
  TIMEOUT 300
  PROCESSORS 2)
target_compile_definitions(test_parallel_commands PRIVATE GDRAG_MPIEXEC="${MPIEXEC_EXECUTABLE}")

# Ranks under a real Slurm (srun, and scancel of a batch job): the Slurm tests' fixture starts
# the one-node cluster; without Slurm the test skips.
gdrag_add_test(slurm_ranks
  SOURCES slurm_ranks_test.cpp
  DEPENDS gdrag_scenario
  TIMEOUT 600
  PROCESSORS 2
  FIXTURE slurm)
