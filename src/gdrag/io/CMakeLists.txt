gdrag_add_part(io
  SOURCES atomic_file.cpp csv.cpp json_file.cpp config.cpp config_override.cpp gnuplot.cpp trajectory.cpp vtk_xml.cpp snapshot.cpp
  DEPENDS gdrag_core tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
