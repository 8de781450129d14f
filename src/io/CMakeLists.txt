# Owned by the io work: list its .cc files here.
rangebrep_stage(io SOURCES
    files.cc
    text_scanner.cc
    grey_image.cc
    png_read.cc
    pgm.cc
    tiff_read.cc
    sun_raster.cc
    png_write.cc
    camera_json.cc
    depth_input.cc
    off_read.cc
    ply_read.cc
    mesh_io.cc
    poses_json.cc
  DEPENDS rangebrep_camera
  PRIVATE_DEPENDS PNG::PNG TIFF::TIFF nlohmann_json::nlohmann_json)
