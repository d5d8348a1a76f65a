mg_test(test_pipeline_cli LABELS integration DEPS mg_core mg_dataprep_h5)
add_dependencies(test_pipeline_cli motiongpt)
target_compile_definitions(test_pipeline_cli PRIVATE
    MG_TEST_PROJECT_VERSION="${PROJECT_VERSION}"
    MG_TEST_TORCH_VERSION="${MG_TORCH_VERSION}")
