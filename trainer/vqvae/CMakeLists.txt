# The motion VQ-VAE: model, weights I/O, the vqvae-train recipe, tokenize, decode and
# import (one file each).
mg_component(trainer_vqvae DEPS mg_trainer_training mg_trainer_runtime mg_core mg_dataprep_h5 mg_dataprep_motion mg_dataprep_npy
             mg_checkpoints_safetensors mg_checkpoints_store)
mg_use_torch(mg_trainer_vqvae)
