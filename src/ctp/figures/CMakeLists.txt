ctp_library(ctp_figures
  SOURCES paths_figure.cc sim_figures.cc sweep_figures.cc paired_figure.cc map_figure.cc
  DEPS ctp_intersection ctp_maps ctp_eval ctp_viz)
