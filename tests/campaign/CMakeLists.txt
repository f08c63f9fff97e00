gdrag_add_test(campaign
  SOURCES campaign_spec_test.cpp campaign_execution_test.cpp subprocess_runner_test.cpp
  DEPENDS gdrag_campaign gdrag_parallel)
# Against a real Slurm: a job stopped by its time limit takes minutes. The fixture starts the
# one-node cluster of scripts/slurm-local.sh where Slurm is installed and none answers, and
# stops it after the last of these tests; without Slurm they skip.
gdrag_add_test(slurm
  SOURCES slurm_test.cpp
  DEPENDS gdrag_campaign
  TIMEOUT 900
  FIXTURE slurm)
add_test(NAME slurm.start COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh start --for-tests)
add_test(NAME slurm.stop COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh stop --for-tests)
set_tests_properties(slurm.start PROPERTIES FIXTURES_SETUP slurm LABELS slurm)
set_tests_properties(slurm.stop PROPERTIES FIXTURES_CLEANUP slurm LABELS slurm)
