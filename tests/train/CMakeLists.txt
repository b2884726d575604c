# Tests of scenarios/train/: the trainers' commands, through the mite binary.
mite_add_test(test_train
  SOURCES slipd_train_test.cpp
  LIBS mite_train mite_test_support)
add_dependencies(test_train mite)
