ctp_library(ctp_viz
  SOURCES canvas.cc
  DEPS ctp_geometry
  PRIVATE_DEPS PkgConfig::CAIRO
  TESTS canvas_test.cc)
