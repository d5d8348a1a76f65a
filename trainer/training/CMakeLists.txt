# The building blocks every training recipe (vqvae-train, finetune, evaluator-train)
# shares: AdamW, the learning-rate schedule, trainer state + resume fingerprint, the
# resume policy, metrics.csv and its curves (loss.png), the flat gradient layout for data parallelism and the stop
# signal. A recipe owns its loop; these own the rules.
mg_component(trainer_training DEPS mg_trainer_distributed mg_checkpoints_store mg_dataprep_render
             mg_checkpoints_safetensors mg_core)
mg_use_torch(mg_trainer_training)
