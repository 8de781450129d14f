# The exact stage and the B-rep's mesh: the only CGAL translation units
# besides synth's convex hull and the solids (DESIGN.md).
rangebrep_stage(geom SOURCES exact_lines.cc face_arrangement.cc brep_assembly.cc
  plane_snap.cc jump_snap.cc brep_mesh.cc DEPENDS rangebrep_camera rangebrep_segment
  PRIVATE_DEPENDS CGAL::CGAL)
