rangebrep_stage(sweep SOURCES sweep.cc
  DEPENDS rangebrep_synth rangebrep_pipeline rangebrep_eval rangebrep_brep)
