# Sampling motions from the fine-tuned LLaMA: constrained decoding, KV-cache batches,
# pose conditions from motion files, and the output files people open.
mg_component(trainer_generate DEPS mg_trainer_llama mg_trainer_distributed mg_trainer_vqvae mg_dataprep_instruct
             mg_dataprep_tokenizer mg_dataprep_render mg_dataprep_bvh mg_dataprep_npy
             mg_dataprep_motion mg_dataprep_h5 mg_core)
mg_use_torch(mg_trainer_generate)
