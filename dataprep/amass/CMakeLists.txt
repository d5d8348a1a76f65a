# AMASS to joint positions: SMPL-H body models, AMASS .npz sequences, forward kinematics,
# and the HumanML3D index.csv crop/mirror rules (docs/formats.md#amass-npz).
mg_component(dataprep_amass DEPS mg_core mg_dataprep_npy)
