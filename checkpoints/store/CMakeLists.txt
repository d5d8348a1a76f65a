# Checkpoint directories: atomic save, manifest + checksums, retention, resume lookup.
mg_component(checkpoints_store DEPS mg_core)
