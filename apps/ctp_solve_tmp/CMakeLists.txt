# TEMPORARY (branch pomdp): builds `ctp_solve_tmp`, the `solve` subcommand alone, until
# apps/ctp/cmd_solve.cc is wired into the real `ctp` executable (then delete this directory).
add_executable(ctp_solve_tmp ${PROJECT_SOURCE_DIR}/apps/ctp/solve_main_tmp.cc ${PROJECT_SOURCE_DIR}/apps/ctp/cmd_solve.cc)
target_include_directories(ctp_solve_tmp PRIVATE ${PROJECT_SOURCE_DIR}/apps/ctp)
target_link_libraries(ctp_solve_tmp PRIVATE ctp_problems CLI11::CLI11 fmt::fmt)
ctp_set_warnings(ctp_solve_tmp)
set_target_properties(ctp_solve_tmp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(CTP_BUILD_TESTS)
  # Bad input: exit status 2 and one line on stderr.
  foreach(args "--problem;nope;--solver;abt;--iterations;10;--runs;1"
               "--problem;tag;--solver;abt;--runs;1"
               "--problem;tag;--solver;abt;--iterations;0;--runs;1"
               "--problem;tag;--solver;xyz;--iterations;10;--runs;1"
               "--problem;rocksample:7;--solver;abt;--iterations;10;--runs;1")
    string(MD5 h "${args}")
    string(SUBSTRING "${h}" 0 8 h)
    add_test(NAME cli_solve_bad_input_${h}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ctp_solve_tmp> "-DARGS=${args}" -DEXPECT=2
                     -P ${PROJECT_SOURCE_DIR}/apps/ctp_solve_tmp/expect_status.cmake)
  endforeach()
  add_test(NAME cli_solve_tiger_runs
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ctp_solve_tmp>
                   "-DARGS=solve;--problem;tiger;--solver;abt;--iterations;200;--runs;3;--json;${PROJECT_BINARY_DIR}/cli_solve_tiger.json"
                   -DEXPECT=0 -P ${PROJECT_SOURCE_DIR}/apps/ctp_solve_tmp/expect_status.cmake)
endif()
