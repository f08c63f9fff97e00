gdrag_add_test(calibration
  SOURCES calibration_spec_test.cpp calibration_search_test.cpp calibration_run_test.cpp
          friction_recovery_test.cpp
  DEPENDS gdrag_calibration)
