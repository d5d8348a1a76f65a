# HumanML3D / KIT-ML dataset folders: split lists, caption files, the TMR KIT annotation
# JSON, and probing of per-clip files (missing vs unreadable).
mg_component(dataprep_layout DEPS mg_core)
