# Helpers that give every target of the project the same warnings, sanitizers and test wiring.

set(CTP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
    # GCC 12 reports false positives on std::vector members of aggregates at -O2 (GCC bug 105562).
    -Wno-maybe-uninitialized)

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
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  ctp_set_warnings(${name})
  if(CTP_BUILD_TESTS AND ARG_TESTS)
    ctp_test(${name}_test SOURCES ${ARG_TESTS} DEPS ${name} ${ARG_TEST_DEPS})
  endif()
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
