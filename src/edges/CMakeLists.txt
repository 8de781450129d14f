rangebrep_stage(edges SOURCES jump_edges.cc normals.cc roof_edges.cc DEPENDS rangebrep_camera)
