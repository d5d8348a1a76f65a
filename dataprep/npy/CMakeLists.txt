# NumPy .npy reader (format 1.0/2.0/3.0) and atomic writer (format 1.0); .npz archives
# (np.savez) through libzip.
mg_component(dataprep_npy DEPS mg_core PkgConfig::LIBZIP)
