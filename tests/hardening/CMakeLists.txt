# Hardening checks (issue 10, docs/RELIABILITY.md): the malformed-input corpus, parser bounds on
# hostile binary inputs, the fuzz seed corpora.
if(TARGET mite_scenarios AND TARGET mite_classify AND TARGET mite_navigate)
  mite_add_test(test_hardening
    SOURCES malformed_corpus_test.cpp parser_bounds_test.cpp input_files_test.cpp input_messages_test.cpp numeric_guards_test.cpp soak_test.cpp interrupt_test.cpp output_folder_test.cpp seeds_test.cpp
            ${PROJECT_SOURCE_DIR}/tests/sweep/sweep_test_support.cpp
    LIBS mite_scenarios mite_classify mite_navigate mite_test_support nlohmann_json::nlohmann_json
    LABELS asan-ci)
  add_dependencies(test_hardening mite)  # the guard, soak and interrupt tests run the binary
endif()
