ctp_library(ctp_pomdp
  SOURCES search_types.cc
  DEPS ctp_common
  TESTS rng_test.cc abt_test.cc pomcp_test.cc arena_test.cc)
