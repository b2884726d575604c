# Tests of autonomy/classify/.
mite_add_test(mite_classify_tests
  SOURCES models_test.cpp model_table_test.cpp datasets_test.cpp trainer_test.cpp train_job_test.cpp frame_classifier_test.cpp pytorch_interop_test.cpp reference_layout_test.cpp
  LIBS mite_classify)
target_include_directories(mite_classify_tests PRIVATE ${PROJECT_SOURCE_DIR})
