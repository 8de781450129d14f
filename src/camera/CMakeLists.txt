rangebrep_stage(camera SOURCES camera.cc point_grid.cc)
