ctp_library(ctp_figures
  SOURCES paths_figure.cc sim_figures.cc
  DEPS ctp_intersection ctp_sim ctp_viz)
