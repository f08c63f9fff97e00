gdrag_add_test(campaign
  SOURCES campaign_spec_test.cpp campaign_execution_test.cpp subprocess_runner_test.cpp
  DEPENDS gdrag_campaign)
