rangebrep_stage(noise SOURCES noise_model.cc DEPENDS rangebrep_camera)
