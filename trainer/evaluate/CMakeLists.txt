# Metrics of the paper (FID, MM-Dist, R-Precision, Diversity, MultiModality, pose
# consistency) and the T2M evaluator networks.
mg_component(trainer_evaluate DEPS mg_dataprep_core mg_checkpoints_safetensors)
mg_use_torch(mg_trainer_evaluate)
