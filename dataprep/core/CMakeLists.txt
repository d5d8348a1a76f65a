# Foundations every library uses: errors, hashing, atomic files, JSON, logging, progress.
mg_component(dataprep_core DEPS spdlog::spdlog Threads::Threads)
