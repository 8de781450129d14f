rangebrep_stage(segment SOURCES regions.cc region_merge.cc plane_fit.cc adjacency.cc
  pixel_bits.cc seeded_growth.cc speckle_fill.cc final_fit.cc
  crease_split.cc crease_planes.cc meaningful_regions.cc DEPENDS rangebrep_edges rangebrep_noise)
