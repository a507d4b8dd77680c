ctp_library(ctp_problems
  SOURCES tiger.cc rocksample.cc tag.cc
  DEPS ctp_pomdp
  TESTS problems_test.cc solver_contract_test.cc tiger_test.cc)
