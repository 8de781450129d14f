# The B-rep's writers (the mesh itself comes from geom/, which triangulates
# faces with holes with CGAL).
rangebrep_stage(brep SOURCES brep.cc DEPENDS rangebrep_io rangebrep_geom rangebrep_render
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
