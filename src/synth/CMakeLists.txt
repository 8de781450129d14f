# Owned by the synth work: list its .cc files here. convex_hull.cc is the
# only file that includes CGAL.
rangebrep_stage(synth SOURCES
    plane2d.cc
    polyhedron.cc
    shapes.cc
    convex_hull.cc
    scene_json.cc
    noise.cc
    synth.cc
    synth_write.cc
    scene_families.cc
  DEPENDS rangebrep_render rangebrep_io
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json CGAL::CGAL)
