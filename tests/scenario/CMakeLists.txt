gdrag_add_test(scenario
  SOURCES deposition_test.cpp gravity_protocol_test.cpp impact_test.cpp checkpoint_test.cpp resume_test.cpp
          plain_resume_test.cpp adaptive_bed_test.cpp
          impact_config_test.cpp progress_test.cpp
  DEPENDS gdrag_scenario)
