# Data-parallel LoRA fine-tuning: sampler, AdamW over flat fp32 buffers, schedules,
# masked loss, checkpoints with exact resume, graceful stop, the training recipe.
mg_component(trainer_finetune DEPS mg_trainer_llama mg_trainer_distributed mg_checkpoints_store
             mg_checkpoints_safetensors mg_dataprep_h5 mg_core)
mg_use_torch(mg_trainer_finetune)
