# LLaMA (HF layout) + LoRA in libtorch: config, model, loader, PEFT export/import.
# No SentencePiece here: its bundled protobuf clashes with libtorch's in one process;
# `motiongpt lm` tokenizes in the pipeline layer.
mg_component(trainer_llama DEPS mg_trainer_runtime mg_core mg_dataprep_npy mg_checkpoints_safetensors)
mg_use_torch(mg_trainer_llama)
