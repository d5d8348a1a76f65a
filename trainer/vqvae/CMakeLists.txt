# The motion VQ-VAE: model, weights I/O, training loop, tokenization and decoding.
mg_component(trainer_vqvae DEPS mg_core mg_dataprep_h5 mg_dataprep_motion mg_dataprep_npy
             mg_checkpoints_safetensors mg_checkpoints_store)
mg_use_torch(mg_trainer_vqvae)
