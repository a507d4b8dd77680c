ctp_library(ctp_eval
  SOURCES sweep.cc agents.cc results.cc summary.cc runner.cc
  DEPS ctp_io ctp_sim ctp_viz fmt::fmt Threads::Threads
  TESTS eval_test.cc
  TEST_DEPS ctp_maps_testing)
