# AMASS source: .npz archives (hostile ones too), SMPL-H body models, forward kinematics
# and the index.csv rules, against the NumPy reference amass_reference.py; and the
# `prepare` command on a folder of AMASS-style captures.
mg_test(test_dataprep_amass LABELS unit DEPS mg_dataprep_amass mg_dataprep_prepare
        SOURCES amass_test_util.cpp test_amass_joints.cpp test_npz_hostile.cpp test_amass_index.cpp
                test_amass_folder.cpp)
mg_test(test_dataprep_amass_cli LABELS integration DEPS mg_core
        SOURCES amass_test_util.cpp test_amass_cli.cpp)
add_dependencies(test_dataprep_amass_cli motiongpt)
