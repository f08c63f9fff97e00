find_package(Ceres REQUIRED)
gdrag_add_part(analysis
  SOURCES statistics.cpp drag_law.cpp synthetic.cpp impact_window.cpp drag_fit.cpp
          depth_profile.cpp effective_stress.cpp trajectory_analysis.cpp figures.cpp
  DEPENDS gdrag_io Ceres::ceres)
