ctp_benchmark(bench_pomdp SOURCES bench_pomdp.cc DEPS ctp_problems)
