gdrag_add_part(dem
  SOURCES material.cpp particles.cpp engine.cpp engine_state.cpp
  DEPENDS gdrag_core)
# sqrt need not set errno (nothing here reads it): no check and call after each root in the
# contact loops. Changes no result.
target_compile_options(gdrag_dem PRIVATE -fno-math-errno)
