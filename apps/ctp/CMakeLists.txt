# The replay viewer's page, built into the tool (replay_html.cc).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/replay_viewer_html.cc
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/replay/viewer.html -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/replay_viewer_html.cc
          -DSYMBOL=kReplayViewerHtml -DNAMESPACE=ctp::app -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/replay/viewer.html ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the replay viewer")
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/replay_viewer_html.cc PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
# The commands and their flags (cli.h), apart from main.cc: the flags fuzz target (fuzz/) parses with them.
add_library(ctp_cli STATIC cli.cc episode_output.cc replay_html.cc replay_links.cc ${CMAKE_CURRENT_BINARY_DIR}/replay_viewer_html.cc cmd_paths.cc cmd_simulate.cc cmd_solve.cc cmd_analyze_ctp.cc cmd_intentions.cc recording_input.cc cmd_sweep.cc cmd_params.cc cmd_replay.cc cmd_paper_figures.cc)
target_include_directories(ctp_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ctp_cli PUBLIC ctp_replay ctp_eval ctp_problems ctp_interaction ctp_maps ctp_io ctp_intersection ctp_figures ctp_viz CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
ctp_set_warnings(ctp_cli)
add_executable(ctp main.cc)
target_link_libraries(ctp PRIVATE ctp_cli)
ctp_set_warnings(ctp)
set_target_properties(ctp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(CTP_BUILD_TESTS)
  ctp_test(ctp_cli_test SOURCES cli_test.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(ctp_cli_test PRIVATE CTP_BINARY="$<TARGET_FILE:ctp>")
  add_dependencies(ctp_cli_test ctp)
endif()

if(CTP_BUILD_TESTS)
  ctp_test(ctp_cli_analyze_ctp_test SOURCES cli_analyze_ctp_test.cc DEPS ctp_interaction_testing ctp_common_testing nlohmann_json::nlohmann_json)
  target_compile_definitions(ctp_cli_analyze_ctp_test PRIVATE CTP_BINARY="$<TARGET_FILE:ctp>")
  add_dependencies(ctp_cli_analyze_ctp_test ctp)
endif()

if(CTP_BUILD_TESTS)
  ctp_test(ctp_cli_intentions_test SOURCES cli_intentions_test.cc DEPS ctp_interaction_testing)
  target_compile_definitions(ctp_cli_intentions_test PRIVATE CTP_BINARY="$<TARGET_FILE:ctp>")
  add_dependencies(ctp_cli_intentions_test ctp)
endif()

if(CTP_BUILD_TESTS)
  ctp_test(ctp_cli_sweep_test SOURCES cli_sweep_test.cc DEPS)
  target_compile_definitions(ctp_cli_sweep_test PRIVATE CTP_BINARY="$<TARGET_FILE:ctp>")
  add_dependencies(ctp_cli_sweep_test ctp)
endif()

if(CTP_BUILD_TESTS)
  ctp_test(ctp_cli_replay_test SOURCES cli_replay_test.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(ctp_cli_replay_test PRIVATE CTP_BINARY="$<TARGET_FILE:ctp>")
  add_dependencies(ctp_cli_replay_test ctp)
endif()

if(CTP_BUILD_TESTS AND NOT CTP_SANITIZE)
  # The viewer in a real browser: Debian's headless chromium over its DevTools pipe
  # (scripts/check_replay_viewer.py); skipped, saying so, where chromium is absent.
  add_test(NAME Replay.Browser COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_replay_viewer.sh $<TARGET_FILE:ctp> ${CMAKE_CURRENT_BINARY_DIR}/replay_test)
  set_tests_properties(Replay.Browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

if(CTP_BUILD_TESTS AND NOT CTP_SANITIZE)
  # SIGKILL at random instants of sweeps, resumes (in the repair of a cut row) and merges, and a
  # full disk (a small tmpfs, as root; skipped otherwise): no finished row lost, duplicated or
  # changed (scripts/fault_injection.py; the full run: --kills 1000).
  find_program(CTP_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  add_test(NAME FaultInjection.KillsAndFullDisk
           COMMAND ${CTP_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/fault_injection.py $<TARGET_FILE:ctp> --kills 30
                   --work ${CMAKE_CURRENT_BINARY_DIR}/fault_injection)
  set_tests_properties(FaultInjection.KillsAndFullDisk PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()

if(CTP_BUILD_TESTS)
  # ctp replay (recorded traffic); cli_replay_test.cc is the replay.html viewer's.
  ctp_test(ctp_cli_traffic_replay_test SOURCES cli_traffic_replay_test.cc DEPS ctp_interaction_testing ctp_common_testing nlohmann_json::nlohmann_json)
  target_compile_definitions(ctp_cli_traffic_replay_test PRIVATE CTP_BINARY="$<TARGET_FILE:ctp>")
  add_dependencies(ctp_cli_traffic_replay_test ctp)
endif()
