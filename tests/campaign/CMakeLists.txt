gdrag_add_test(campaign
  SOURCES campaign_spec_test.cpp campaign_execution_test.cpp subprocess_runner_test.cpp
  DEPENDS gdrag_campaign)
# Against a real Slurm (scripts/slurm-local.sh): a job stopped by its time limit takes minutes.
gdrag_add_test(slurm
  SOURCES slurm_test.cpp
  DEPENDS gdrag_campaign
  TIMEOUT 900)
