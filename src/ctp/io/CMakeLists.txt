ctp_library(ctp_io
  SOURCES yaml_reader.cc params_yaml.cc intersection_file.cc scenario_file.cc sweep_file.cc
  DEPS ctp_eval ctp_maps yaml-cpp nlohmann_json::nlohmann_json
  TESTS yaml_reader_test.cc intersection_file_test.cc scenario_file_test.cc shipped_scenarios_test.cc sweep_file_test.cc profile_test.cc range_errors_test.cc
  TEST_DEPS ctp_maps_testing ctp_common_testing)
