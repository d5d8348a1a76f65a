# Data-parallel LoRA fine-tuning: sampler, masked loss, the recipe (its building blocks
# are trainer/training's).
mg_component(trainer_finetune DEPS mg_trainer_training mg_trainer_llama mg_trainer_distributed mg_checkpoints_store
             mg_checkpoints_safetensors mg_dataprep_h5 mg_dataprep_tokenizer mg_core)
mg_use_torch(mg_trainer_finetune)
