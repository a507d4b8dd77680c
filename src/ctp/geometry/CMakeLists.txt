ctp_library(ctp_geometry
  SOURCES segment.cc path.cc
  DEPS ctp_common
  TESTS vec2_test.cc segment_test.cc path_test.cc)
