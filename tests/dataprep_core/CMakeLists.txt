mg_test(test_dataprep_core LABELS unit DEPS mg_dataprep_core)
