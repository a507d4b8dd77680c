ctp_library(ctp_leftturn
  SOURCES scene.cc model.cc
  DEPS ctp_intersection
  TESTS model_test.cc)
