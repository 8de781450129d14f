rangebrep_stage(batch SOURCES batch.cc
  DEPENDS rangebrep_pipeline rangebrep_brep rangebrep_io rangebrep_step
  PRIVATE_DEPENDS TBB::tbb)
