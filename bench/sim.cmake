mite_add_bench(bench_sim SOURCES sim_event_queue.cpp sim_random.cpp sim_world.cpp LIBS mite_world mite_scenarios)
