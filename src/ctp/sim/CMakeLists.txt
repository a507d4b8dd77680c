ctp_library(ctp_sim
  SOURCES world.cc agent.cc episode.cc
  DEPS ctp_leftturn
  TESTS world_test.cc episode_test.cc)
