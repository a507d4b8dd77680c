ctp_library(ctp_scene
  SOURCES scene.cc kinematics.cc all_way_stop.cc
  DEPS ctp_intersection
  TESTS scene_test.cc kinematics_test.cc all_way_stop_test.cc)
