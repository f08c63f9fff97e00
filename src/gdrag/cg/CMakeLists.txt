gdrag_add_part(cg
  SOURCES kernel.cpp quadrature.cpp grid.cpp cell_list.cpp fields.cpp field_output.cpp
          cavity.cpp cavity_plot.cpp series.cpp
  DEPENDS gdrag_io OpenMP::OpenMP_CXX)
