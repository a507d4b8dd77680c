# Fuzz targets, one per parser (docs/evaluation.md, "Fuzzing"; targets.h).
#  - Every build: ctp_fuzz_replay runs the kept inputs (regressions/<target>/, each one a crash
#    found and fixed) and every prefix of the shipped files through the targets (CTest Fuzz.*).
#  - -DCTP_FUZZ=ON with clang (scripts/run_fuzz.sh): one libFuzzer binary per target, fuzz_<target>,
#    with AddressSanitizer and UndefinedBehaviorSanitizer over the whole tree.
add_library(ctp_fuzz_targets STATIC targets.cc flags.cc)
target_link_libraries(ctp_fuzz_targets PUBLIC ctp_io ctp_maps ctp_interaction ctp_problems ctp_cli)
target_compile_definitions(ctp_fuzz_targets PRIVATE CTP_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ctp_set_warnings(ctp_fuzz_targets)

# The targets, the one list of their names: targets.cc defines each (Fuzz.TargetList checks that it
# defines these and no others), scripts/run_fuzz.sh reads this line.
set(CTP_FUZZ_TARGETS scenario_yaml intersection_yaml paths_yaml sweep_yaml lanelet_osm tracks_csv report_json flags)

if(CTP_FUZZ)
  foreach(t ${CTP_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_main.cc)
    target_link_libraries(fuzz_${t} PRIVATE ctp_fuzz_targets)
    target_compile_definitions(fuzz_${t} PRIVATE CTP_FUZZ_TARGET="${t}")
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(CTP_BUILD_TESTS)
  add_executable(ctp_fuzz_replay replay.cc)
  target_link_libraries(ctp_fuzz_replay PRIVATE ctp_fuzz_targets)
  ctp_set_warnings(ctp_fuzz_replay)
  add_test(NAME Fuzz.TargetList COMMAND ctp_fuzz_replay --check-targets ${CTP_FUZZ_TARGETS})
  # Each target's seeds: the shipped files of its kind (data/) where there are any, else corpus/<target>/.
  set(seeds_scenario_yaml ${PROJECT_SOURCE_DIR}/data/scenarios)
  set(seeds_intersection_yaml ${PROJECT_SOURCE_DIR}/data/intersections)
  set(seeds_sweep_yaml ${PROJECT_SOURCE_DIR}/data/sweeps)
  foreach(t ${CTP_FUZZ_TARGETS})
    set(kept ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    if(EXISTS ${kept})
      add_test(NAME Fuzz.Regressions.${t} COMMAND ctp_fuzz_replay ${t} ${kept})
    endif()
    # Every prefix of every seed file (cut at each line end and 64 points between): a clear error
    # or a parse, never a crash or another exception.
    if(NOT DEFINED seeds_${t})
      set(seeds_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    endif()
    add_test(NAME Fuzz.Prefixes.${t} COMMAND ctp_fuzz_replay --prefixes ${t} ${seeds_${t}})
  endforeach()
endif()
