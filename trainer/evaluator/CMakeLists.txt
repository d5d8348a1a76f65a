# The text-motion evaluator: the T2M networks, their text side, the embedding metrics
# (FID, R-Precision, MM-Dist, Diversity, MultiModality), import, and the evaluator-train
# recipe.
mg_component(trainer_evaluator DEPS mg_trainer_training mg_trainer_runtime mg_dataprep_h5 mg_dataprep_motion
             mg_dataprep_npy mg_checkpoints_safetensors mg_core)
mg_use_torch(mg_trainer_evaluator)
