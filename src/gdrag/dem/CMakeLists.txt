gdrag_add_part(dem
  SOURCES material.cpp particles.cpp cell_grid.cpp grain_pairs.cpp force_blocks.cpp
          wall_contacts.cpp large_particles.cpp engine.cpp integration.cpp pair_pass.cpp
          large_particle_forces.cpp diagnostics.cpp engine_state.cpp
          adaptive_activity.cpp decomposition.cpp split_study.cpp
  DEPENDS gdrag_core gdrag_parallel)
# sqrt need not set errno (nothing here reads it): no check and call after each root in the
# contact loops. Floating-point exceptions are not trapped either (nothing here enables traps),
# so the compiler may compute the sliding branch's root and division in every vector lane and
# keep the lanes that slide: without AVX-512's masks (AVX2, x86-64-v3) the contact law's loop
# is not vectorised otherwise. Neither changes a result.
target_compile_options(gdrag_dem PRIVATE -fno-math-errno -fno-trapping-math)
