gdrag_add_part(dem
  SOURCES material.cpp particles.cpp engine.cpp engine_state.cpp
  DEPENDS gdrag_core)
