# The exact stage: the only CGAL translation units besides solids (DESIGN.md).
rangebrep_stage(geom SOURCES exact_lines.cc face_arrangement.cc brep_assembly.cc
  DEPENDS rangebrep_brep rangebrep_camera rangebrep_segment
  PRIVATE_DEPENDS CGAL::CGAL)
