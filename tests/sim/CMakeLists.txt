mite_add_test(test_sim
  SOURCES event_queue_test.cpp random_test.cpp normal_ziggurat_test.cpp trace_test.cpp output_file_test.cpp world_test.cpp
  LIBS mite_world)
# The kernel alone, without the ODE world on the link line: validation problems, op counts and
# device rates are what every floor above links.
mite_add_test(kernel_tests
  SOURCES problems_test.cpp op_counts_test.cpp
  LIBS mite_kernel)
