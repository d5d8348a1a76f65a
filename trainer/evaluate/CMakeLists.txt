# `evaluate`: the paper's metrics (FID, MM-Dist, R-Precision, Diversity, pose
# consistency, condition reproduction) over the generated motions, caption metrics (BLEU,
# ROUGE-L, CIDEr-D) over generated captions, and the report.
mg_component(trainer_evaluate DEPS mg_dataprep_synthetic mg_trainer_evaluator mg_trainer_training mg_trainer_generate mg_dataprep_render mg_trainer_distributed mg_dataprep_instruct mg_dataprep_h5
             mg_dataprep_npy mg_checkpoints_safetensors mg_core)
mg_use_torch(mg_trainer_evaluate)
