gdrag_add_test(analysis
  SOURCES drag_law_test.cpp drag_fit_test.cpp trajectory_analysis_test.cpp run_summary_test.cpp
          cli_test.cpp committed_results_test.cpp measured_law_test.cpp
  DEPENDS gdrag_analysis)
