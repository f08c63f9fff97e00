gdrag_add_part(calibration
  SOURCES calibration_spec.cpp gaussian_process.cpp calibration_search.cpp calibration_run.cpp
  DEPENDS gdrag_campaign gdrag_scenario gdrag_analysis gdrag_io)
