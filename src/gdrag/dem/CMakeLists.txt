gdrag_add_part(dem
  SOURCES material.cpp particles.cpp engine.cpp
  DEPENDS gdrag_core)
