mg_test(test_pipeline_config LABELS unit DEPS mg_pipeline)
