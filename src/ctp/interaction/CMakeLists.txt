ctp_library(ctp_interaction
  SOURCES tracks.cc lanelet_map.cc intersection_map.cc onset.cc kmeans.cc analysis.cc map_turns.cc
  DEPS ctp_geometry ctp_intersection fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE_DEPS pugixml::pugixml ${GeographicLib_LIBRARIES}
  TESTS test_fixtures.cc tracks_test.cc lanelet_map_test.cc intersection_map_test.cc onset_test.cc kmeans_test.cc analysis_test.cc
  TEST_DEPS fmt::fmt)
target_include_directories(ctp_interaction PRIVATE ${GeographicLib_INCLUDE_DIRS})
