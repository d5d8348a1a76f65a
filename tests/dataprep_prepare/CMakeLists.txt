# prepare: building blocks (unit), and end to end (integration) on small real layouts
# (fixtures), synthetic and BVH sources, every kind of bad input (in-process and through
# the CLI), and the written layout (h5py, h5dump). The CLI cases need the built binary.
mg_test(test_dataprep_prepare_parts LABELS unit DEPS mg_dataprep_prepare
        SOURCES test_prepare_parts.cpp)
mg_test(test_dataprep_prepare LABELS integration DEPS mg_dataprep_prepare
        SOURCES prepare_fixture.cpp test_prepare_layout.cpp test_prepare_bad_input.cpp
                test_prepare_generated.cpp test_prepare_kit.cpp)
add_dependencies(test_dataprep_prepare motiongpt)
