ctp_library(ctp_sim
  SOURCES world.cc agent.cc episode.cc
  DEPS ctp_leftturn
  TESTS world_test.cc episode_test.cc)
if(CTP_BUILD_TESTS)
  # Closed-loop safety over the shipped scenario files (read with ctp_io, the layer above).
  ctp_test(ctp_safety_test SOURCES safety_test.cc DEPS ctp_io)
endif()
