ctp_library(ctp_leftturn
  SOURCES scene.cc model.cc intention_filter.cc planner.cc
  DEPS ctp_intersection ctp_pomdp
  TESTS model_test.cc intention_filter_test.cc planner_test.cc)
