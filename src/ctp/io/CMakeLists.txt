ctp_library(ctp_io
  SOURCES yaml_reader.cc intersection_file.cc scenario_file.cc
  DEPS ctp_intersection ctp_maps ctp_sim yaml-cpp nlohmann_json::nlohmann_json
  TESTS yaml_reader_test.cc intersection_file_test.cc scenario_file_test.cc
  TEST_DEPS ctp_maps_testing)
