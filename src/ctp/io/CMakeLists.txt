ctp_library(ctp_io
  SOURCES yaml_reader.cc intersection_file.cc
  DEPS ctp_intersection yaml-cpp
  TESTS yaml_reader_test.cc intersection_file_test.cc)
