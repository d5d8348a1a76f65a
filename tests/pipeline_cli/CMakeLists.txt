mg_test(test_pipeline_cli LABELS integration DEPS mg_core)
add_dependencies(test_pipeline_cli motiongpt)
