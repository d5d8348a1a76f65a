# The `prepare` stage: dataset readers -> features -> motions.h5.
mg_component(dataprep_prepare DEPS mg_dataprep_core)
