ctp_library(ctp_problems
  SOURCES tiger.cc rocksample.cc tag.cc solve.cc
  DEPS ctp_pomdp
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  TESTS problems_test.cc solver_contract_test.cc tiger_test.cc solve_test.cc knowledge_test.cc
  TEST_DEPS ctp_pomdp_testing ctp_common_testing)
