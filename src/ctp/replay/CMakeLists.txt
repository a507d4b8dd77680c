ctp_library(ctp_replay
  SOURCES recording.cc catalogue.cc inserted.cc replay_world.cc run.cc runner.cc summary.cc figures.cc
  DEPS ctp_figures ctp_eval ctp_interaction ctp_maps ctp_viz fmt::fmt nlohmann_json::nlohmann_json Threads::Threads
  TESTS replay_test.cc
  TEST_DEPS ctp_interaction_testing)
