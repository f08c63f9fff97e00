find_package(Ceres REQUIRED)
gdrag_add_part(analysis
  SOURCES statistics.cpp drag_law.cpp synthetic.cpp impact_window.cpp drag_fit.cpp
          depth_profile.cpp effective_stress.cpp trajectory_analysis.cpp figures.cpp
          scaling_laws.cpp run_summary.cpp summary_figures.cpp prediction.cpp measured_law.cpp
  DEPENDS gdrag_io Ceres::ceres)
