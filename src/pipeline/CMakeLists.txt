rangebrep_stage(pipeline SOURCES segmentation.cc segcomp.cc debug_images.cc
  reconstruction.cc
  DEPENDS rangebrep_edges rangebrep_segment rangebrep_lines rangebrep_eval
  rangebrep_geom rangebrep_brep)
