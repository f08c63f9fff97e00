gdrag_add_test(dem
  SOURCES chung_ooi_test.cpp contact_law_test.cpp conservation_test.cpp neighbor_test.cpp material_test.cpp engine_state_test.cpp particles_test.cpp resting_test.cpp hooke_test.cpp
          adaptive_activity_test.cpp split_study_test.cpp
  DEPENDS gdrag_scenario)
