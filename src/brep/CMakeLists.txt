rangebrep_stage(brep SOURCES brep.cc DEPENDS rangebrep_io
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
