ctp_library(ctp_maps
  SOURCES lanelet_map.cc junctions.cc map_turns.cc map_site.cc traffic_rules.cc
  DEPS ctp_geometry ctp_intersection fmt::fmt
  PRIVATE_DEPS pugixml::pugixml ${GeographicLib_LIBRARIES}
  TESTS lanelet_map_test.cc junctions_test.cc map_turns_test.cc map_site_test.cc traffic_rules_test.cc
  TEST_DEPS ctp_maps_testing ctp_common_testing)
# Boost.Geometry (header-only): the R-tree of junctions.cc.
target_include_directories(ctp_maps PRIVATE ${GeographicLib_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS})

if(CTP_BUILD_TESTS)
  # Synthetic maps for the tests (library and CLI); never built into the tool.
  add_library(ctp_maps_testing STATIC test_fixtures.cc)
  target_link_libraries(ctp_maps_testing PUBLIC ctp_maps fmt::fmt)
  ctp_set_warnings(ctp_maps_testing)
endif()
