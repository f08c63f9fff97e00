gdrag_add_test(calibration
  SOURCES calibration_spec_test.cpp calibration_search_test.cpp calibration_run_test.cpp
          friction_recovery_test.cpp
  DEPENDS gdrag_calibration
  # FrictionRecovery prepares and hits eight beds: about a minute on a quiet core.
  TIMEOUT 600)
