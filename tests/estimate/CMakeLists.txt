# Tests of autonomy/estimate/.
mite_add_test(estimate_tests
  SOURCES state_estimator_test.cpp
  LIBS mite_estimate)
