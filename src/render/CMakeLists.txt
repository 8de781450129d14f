rangebrep_stage(render SOURCES render.cc DEPENDS rangebrep_camera)
