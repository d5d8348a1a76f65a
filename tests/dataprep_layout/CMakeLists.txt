mg_test(test_dataprep_layout LABELS unit DEPS mg_dataprep_layout)
