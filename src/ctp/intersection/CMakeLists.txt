ctp_library(ctp_intersection
  SOURCES turn.cc intersection.cc conflict.cc
  DEPS ctp_geometry
  TESTS turn_test.cc intersection_test.cc conflict_test.cc
  TEST_DEPS ctp_common_testing)
