ctp_library(ctp_baselines
  SOURCES rules.cc
  DEPS ctp_scene
  TESTS rules_test.cc)
