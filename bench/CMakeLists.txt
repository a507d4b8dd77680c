ctp_benchmark(bench_frenet SOURCES bench_frenet.cc DEPS ctp_geometry)
