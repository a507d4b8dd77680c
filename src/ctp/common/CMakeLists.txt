ctp_library(ctp_common
  SOURCES safe_file.cc
  TESTS text_file_test.cc json_strict_test.cc stats_test.cc params_test.cc safe_file_test.cc
  TEST_DEPS nlohmann_json::nlohmann_json)
