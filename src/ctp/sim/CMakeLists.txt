ctp_library(ctp_sim
  SOURCES world.cc episode.cc comfort.cc avoidability.cc
  DEPS ctp_scene
  TESTS world_test.cc episode_test.cc comfort_test.cc avoidability_test.cc)
