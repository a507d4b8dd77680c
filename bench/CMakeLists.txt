ctp_benchmark(bench_frenet SOURCES bench_frenet.cc DEPS ctp_geometry)
ctp_benchmark(bench_pomdp SOURCES bench_pomdp.cc DEPS ctp_problems)
ctp_benchmark(bench_interaction SOURCES bench_interaction.cc DEPS ctp_interaction)
add_executable(bench_planner bench_planner.cc)
target_link_libraries(bench_planner PRIVATE ctp_io)
target_compile_definitions(bench_planner PRIVATE CTP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ctp_set_warnings(bench_planner)
# The C++ side of bench/bench_python.py (the Python module's overhead).
add_executable(bench_python_twin bench_python_twin.cc)
target_link_libraries(bench_python_twin PRIVATE ctp_io)
ctp_set_warnings(bench_python_twin)
# Where a replay's time goes: the leaf heuristic with eight vehicles, and MA replay episodes.
ctp_benchmark(bench_replay SOURCES bench_replay.cc DEPS ctp_replay ctp_common_testing)
target_compile_definitions(bench_replay PRIVATE CTP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
