mite_add_test(test_sim
  SOURCES test_event_queue.cpp test_random.cpp test_normal_ziggurat.cpp test_trace.cpp test_output_file.cpp test_world.cpp
  LIBS mite_sim)
