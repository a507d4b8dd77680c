ctp_library(ctp_leftturn
  SOURCES model.cc policies.cc shield.cc intention_filter.cc planner.cc path_choice.cc agent.cc profile.cc unheld_guard.cc
  DEPS ctp_scene ctp_pomdp
  TESTS model_test.cc intention_filter_test.cc planner_test.cc unheld_guard_test.cc profile_test.cc path_choice_test.cc
  TEST_DEPS ctp_common_testing)
