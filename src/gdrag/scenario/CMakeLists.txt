gdrag_add_part(scenario
  SOURCES simulation_spec.cpp packing_file.cpp run.cpp
  DEPENDS gdrag_dem gdrag_io)
