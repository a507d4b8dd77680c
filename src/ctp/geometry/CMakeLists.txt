ctp_library(ctp_geometry
  SOURCES segment.cc path.cc sampled_path.cc footprint.cc
  DEPS ctp_common
  TESTS vec2_test.cc segment_test.cc path_test.cc sampled_path_test.cc footprint_test.cc)
