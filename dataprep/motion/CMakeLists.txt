# HumanML3D / KIT-ML motion math: skeletons, quaternions, feature extraction (263/251-D),
# recovery, mirroring, statistics. Plain C++, no torch (docs/motion-representation.md).
mg_component(dataprep_motion DEPS mg_core)
