mg_test(test_dataprep_npy LABELS unit DEPS mg_dataprep_npy)
