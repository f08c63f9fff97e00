gdrag_add_part(core
  SOURCES error.cpp interrupt.cpp
  DEPENDS Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX)
