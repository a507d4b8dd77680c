ctp_benchmark(bench_frenet SOURCES bench_frenet.cc DEPS ctp_geometry)
ctp_benchmark(bench_pomdp SOURCES bench_pomdp.cc DEPS ctp_problems)
ctp_benchmark(bench_interaction SOURCES bench_interaction.cc DEPS ctp_interaction)
