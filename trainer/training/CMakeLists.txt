# The building blocks every training recipe (vqvae-train, finetune, evaluator-train)
# shares: AdamW, the learning-rate schedule, trainer state + resume fingerprint, the
# resume policy, metrics.csv and its curves (loss.png), the flat gradient layout for data parallelism and the stop
# signal. A recipe owns its loop; these own the rules.
mg_component(trainer_training DEPS mg_trainer_distributed mg_checkpoints_store mg_dataprep_render
             mg_checkpoints_safetensors mg_core)
mg_use_torch(mg_trainer_training)

# The one-pass AdamW loop's own options (fused_adamw.cpp says why); a file with its own
# options compiles outside the unity batches, and without the precompiled <torch/torch.h>
# (built with other math flags; the file includes only ATen/Parallel.h).
set_source_files_properties(fused_adamw.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-ffp-contract=off"
                            SKIP_PRECOMPILE_HEADERS ON)
