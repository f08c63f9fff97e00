gdrag_add_part(campaign
  SOURCES campaign_spec.cpp campaign_plan.cpp campaign_runner.cpp campaign_execution.cpp slurm.cpp
  DEPENDS gdrag_analysis gdrag_io)
