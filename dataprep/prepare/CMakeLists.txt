# The `prepare` stage: dataset readers -> features -> motions.h5.
mg_component(dataprep_prepare DEPS mg_core mg_dataprep_h5 mg_dataprep_layout
             mg_dataprep_motion mg_dataprep_npy mg_dataprep_bvh mg_dataprep_synthetic
             mg_dataprep_amass)
