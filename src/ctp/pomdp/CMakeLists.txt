ctp_library(ctp_pomdp
  SOURCES search_types.cc
  DEPS ctp_common
  TESTS rng_test.cc abt_test.cc pomcp_test.cc arena_test.cc
  TEST_DEPS ctp_pomdp_testing)

# testing/: headers for tests only (inspectors of the solvers' and arenas' insides, the corridor
# model), not part of the library's interface; only tests link this target.
add_library(ctp_pomdp_testing INTERFACE)
target_link_libraries(ctp_pomdp_testing INTERFACE ctp_pomdp)
