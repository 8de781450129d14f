# Owned by the eval work: list its .cc files here.
rangebrep_stage(eval SOURCES hoover.cc mesh_metrics.cc plane_fit.cc
  mesh_render.cc scene.cc eval.cc eval_json.cc true_objects.cc
  DEPENDS rangebrep_render rangebrep_io
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
