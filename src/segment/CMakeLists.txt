rangebrep_stage(segment SOURCES regions.cc plane_fit.cc adjacency.cc DEPENDS rangebrep_edges)
