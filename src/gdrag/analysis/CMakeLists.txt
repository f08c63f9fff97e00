find_package(Ceres REQUIRED)
gdrag_add_part(analysis
  SOURCES statistics.cpp drag_law.cpp synthetic.cpp impact_window.cpp drag_fit.cpp
  DEPENDS gdrag_io Ceres::ceres)
