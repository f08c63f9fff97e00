gdrag_add_test(analysis
  SOURCES drag_law_test.cpp drag_fit_test.cpp trajectory_analysis_test.cpp
  DEPENDS gdrag_analysis)
