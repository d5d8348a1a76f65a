mg_test(test_dataprep_h5 LABELS unit DEPS mg_dataprep_h5)
