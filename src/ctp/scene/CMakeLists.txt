ctp_library(ctp_scene
  SOURCES scene.cc kinematics.cc
  DEPS ctp_intersection
  TESTS scene_test.cc kinematics_test.cc)
