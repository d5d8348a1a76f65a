mg_test(test_dataprep_bvh LABELS unit DEPS mg_dataprep_bvh)
