ctp_library(ctp_scene
  SOURCES scene.cc
  DEPS ctp_intersection
  TESTS scene_test.cc)
