ctp_library(ctp_figures
  SOURCES paths_figure.cc
  DEPS ctp_intersection ctp_viz)
