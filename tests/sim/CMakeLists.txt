mite_add_test(test_sim
  SOURCES event_queue_test.cpp random_test.cpp normal_ziggurat_test.cpp trace_test.cpp output_file_test.cpp world_test.cpp
  LIBS mite_sim)
