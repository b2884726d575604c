# Hardening checks (issue 10, docs/RELIABILITY.md): the malformed-input corpus, parser bounds on
# hostile binary inputs, the fuzz seed corpora.
if(TARGET mite_scenarios AND TARGET mite_classify AND TARGET mite_navigate)
  mite_add_test(test_hardening
    SOURCES test_malformed_corpus.cpp test_parser_bounds.cpp test_input_files.cpp test_input_messages.cpp test_numeric_guards.cpp test_soak.cpp test_interrupt.cpp test_output_folder.cpp test_seeds.cpp
            ${PROJECT_SOURCE_DIR}/tests/sweep/sweep_test_support.cpp
    LIBS mite_scenarios mite_classify mite_navigate mite_test_support nlohmann_json::nlohmann_json
    LABELS asan-ci)
  add_dependencies(test_hardening mite)  # the guard, soak and interrupt tests run the binary
endif()
