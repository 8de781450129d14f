# Jump lines (thesis 3.2.2, 3.2.6). Reads only the plain structs of edges.h
# and segment.h.
rangebrep_stage(lines
  SOURCES hough.cc hough_space.cc line_finder.cc line_fit.cc jump_labels.cc
  DEPENDS rangebrep_edges rangebrep_segment rangebrep_camera)
