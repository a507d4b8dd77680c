ctp_library(ctp_interaction
  SOURCES tracks.cc passage.cc onset.cc kmeans.cc analysis.cc ctp_analysis.cc intention_eval.cc intention_report.cc
  DEPS ctp_maps ctp_leftturn ctp_geometry fmt::fmt nlohmann_json::nlohmann_json
  TESTS tracks_test.cc passage_test.cc onset_test.cc kmeans_test.cc analysis_test.cc e2e_test.cc intention_eval_test.cc
  TEST_DEPS ctp_interaction_testing ctp_common_testing)

if(CTP_BUILD_TESTS)
  # Synthetic tracks on the synthetic maps of ctp_maps_testing; never built into the tool.
  add_library(ctp_interaction_testing STATIC test_fixtures.cc)
  target_link_libraries(ctp_interaction_testing PUBLIC ctp_interaction ctp_maps_testing fmt::fmt)
  ctp_set_warnings(ctp_interaction_testing)
endif()
