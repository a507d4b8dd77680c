ctp_library(ctp_eval
  SOURCES scenario.cc sweep.cc results.cc summary.cc paired.cc row_files.cc runner.cc
  DEPS ctp_leftturn ctp_sim ctp_baselines fmt::fmt nlohmann_json::nlohmann_json Threads::Threads
  TESTS eval_test.cc scenario_test.cc paired_test.cc row_files_test.cc path_choice_test.cc)
