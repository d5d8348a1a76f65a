# Procedural, deterministic motion dataset (action families with captioned parameters).
mg_component(dataprep_synthetic DEPS mg_core mg_dataprep_motion mg_dataprep_bvh)
