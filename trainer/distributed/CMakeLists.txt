# Data-parallel communication behind a small interface (no torch: float buffers only).
mg_component(trainer_distributed DEPS mg_core MPI::MPI_C)
