mg_test(test_core LABELS unit DEPS mg_core)
