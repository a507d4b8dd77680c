ctp_library(ctp_interaction
  SOURCES tracks.cc lanelet_map.cc intersection_map.cc onset.cc kmeans.cc analysis.cc map_turns.cc
  DEPS ctp_geometry ctp_intersection fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE_DEPS pugixml::pugixml ${GeographicLib_LIBRARIES}
  TESTS tracks_test.cc lanelet_map_test.cc intersection_map_test.cc onset_test.cc kmeans_test.cc analysis_test.cc
        e2e_test.cc map_site_test.cc
  TEST_DEPS ctp_interaction_testing ctp_scene)
target_include_directories(ctp_interaction PRIVATE ${GeographicLib_INCLUDE_DIRS})

if(CTP_BUILD_TESTS)
  # Synthetic maps and tracks for the tests (library and CLI); never built into the tool.
  add_library(ctp_interaction_testing STATIC test_fixtures.cc)
  target_link_libraries(ctp_interaction_testing PUBLIC ctp_interaction fmt::fmt)
  ctp_set_warnings(ctp_interaction_testing)
endif()
