# Helpers that give every target of the project the same warnings, sanitizers, test wiring and
# install rules.

include(GNUInstallDirs)

set(CTP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
    # GCC 12 reports false positives on std::vector members of aggregates at -O2 (GCC bug 105562).
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

if(CTP_FUZZ)
  # The fuzz build (fuzz/CMakeLists.txt): coverage for libFuzzer and both sanitizers everywhere.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CTP_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CTP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

function(ctp_set_warnings target)
  target_compile_options(${target} PRIVATE ${CTP_WARNINGS})
  if(CTP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ctp_library(NAME SOURCES ... DEPS ... [TESTS ... TEST_DEPS ...])
# One library per component; its tests sit beside it and form one test executable.
function(ctp_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS;TESTS;TEST_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  ctp_set_warnings(${name})
  ctp_export(${name})
  if(CTP_BUILD_TESTS AND ARG_TESTS)
    ctp_test(${name}_test SOURCES ${ARG_TESTS} DEPS ${name} ${ARG_TEST_DEPS})
  endif()
endfunction()

# ctp_export(NAME): the library as ctp::<layer> (ctp_geometry -> ctp::geometry), in the build tree
# and in the installed package (cmake/CtpPackage.cmake): the target joins the export set and the
# public headers of its directory are installed under include/ctp/<layer>/. Test-only code stays
# out: the testing/ folders, test_fixtures.h and the *_testing targets (never passed here).
function(ctp_export name)
  string(REGEX REPLACE "^ctp_" "" layer ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${layer})
  add_library(ctp::${layer} ALIAS ${name})
  install(TARGETS ${name} EXPORT ctpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ctp/${layer}
          FILES_MATCHING PATTERN "*.h" PATTERN "testing" EXCLUDE PATTERN "test_fixtures.h" EXCLUDE PATTERN "*_test.h" EXCLUDE)
endfunction()

# ctp_test(NAME SOURCES ... DEPS ...): a GoogleTest executable registered with gtest_discover_tests.
function(ctp_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CTP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ctp_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT "CTP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# ctp_benchmark(NAME SOURCES ... DEPS ...): a Google Benchmark program (not a test).
function(ctp_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  ctp_set_warnings(${name})
endfunction()
