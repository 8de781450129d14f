rangebrep_stage(edges SOURCES despeckle.cc jump_edges.cc normals.cc roof_edges.cc data_border.cc simd_clones.h DEPENDS rangebrep_camera)
