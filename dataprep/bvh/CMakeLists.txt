# BVH mocap: parser, forward kinematics, CMU/SMPL joint maps -> RawClip, and the writer.
mg_component(dataprep_bvh DEPS mg_core mg_dataprep_motion mg_dataprep_layout)
