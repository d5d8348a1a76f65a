# HDF5 file layer: the RAII wrapper (h5io) and the project's file schemas
# (motions.h5 here; codes.h5 and instructions.h5 by their stages' owners). The split
# names come from the dataset layout.
mg_component(dataprep_h5 DEPS mg_core mg_hdf5 mg_dataprep_layout)
