gdrag_add_part(scenario
  SOURCES simulation_spec.cpp material_presets.cpp packing_file.cpp run.cpp
          deposition.cpp bed_metrics.cpp impact_spec.cpp checkpoint.cpp progress.cpp
          gravity_protocol.cpp impact_stage.cpp impact_run.cpp rank_agreement.cpp
  DEPENDS gdrag_dem gdrag_io)
