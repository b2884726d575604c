# Tests of autonomy/nn/.
mite_add_test(mite_nn_tests
  SOURCES gradients_test.cpp layers_test.cpp safetensors_test.cpp npy_test.cpp optim_test.cpp quantize_test.cpp
  LIBS mite_nn)
target_include_directories(mite_nn_tests PRIVATE ${PROJECT_SOURCE_DIR})
