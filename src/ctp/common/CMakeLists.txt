ctp_library(ctp_common
  SOURCES safe_file.cc
  TESTS text_file_test.cc json_strict_test.cc stats_test.cc params_test.cc safe_file_test.cc
  TEST_DEPS ctp_common_testing nlohmann_json::nlohmann_json)

# testing/: headers for tests (and benchmarks) only: the error-message helper and where the
# recorded INTERACTION data is found; not part of the library's interface.
add_library(ctp_common_testing INTERFACE)
target_link_libraries(ctp_common_testing INTERFACE ctp_common)
