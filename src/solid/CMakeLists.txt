# Closed solids from the B-rep (issue 5). nef_solid.cc is the only
# translation unit that instantiates Nef_polyhedron_3 (slow to compile).
rangebrep_stage(solid SOURCES scene_objects.cc view_solid.cc nef_solid.cc
  solid_score.cc fuse.cc unexplained.cc view_agreement.cc polygon_triangles.cc
  face_merge.cc plane_cells.cc face_loops.cc fuse_step.cc
  DEPENDS rangebrep_pipeline rangebrep_brep rangebrep_geom rangebrep_io rangebrep_step
  PRIVATE_DEPENDS CGAL::CGAL gmpxx gmp nlohmann_json::nlohmann_json)
