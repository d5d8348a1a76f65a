# What every library stands on: errors, logging, JSON, hashing, atomic files, progress,
# threads, strings, seeded random streams. No libtorch, no HDF5, no MPI; SHA-256 is
# OpenSSL's (libcrypto).
mg_component(core DEPS spdlog::spdlog Threads::Threads OpenSSL::Crypto)
