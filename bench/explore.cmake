# Benchmarks of autonomy/explore/: planning, coverage and the frontier policy on the example arena.
mite_add_bench(explore_bench SOURCES explore_bench.cpp LIBS mite_explore)
