# The demo's base model: a random LLaMA in the HF layout around the trained tokenizer.
mg_component(trainer_base_lm DEPS mg_trainer_llama mg_dataprep_tokenizer mg_core)
mg_use_torch(mg_trainer_base_lm)
