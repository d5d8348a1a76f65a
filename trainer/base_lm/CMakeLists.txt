# The demo's base model: a LLaMA in the HF layout around the trained tokenizer, random or
# pretrained as a plain language model on the dataset's text.
mg_component(trainer_base_lm DEPS mg_trainer_finetune mg_trainer_training mg_trainer_distributed mg_trainer_llama mg_dataprep_tokenizer
             mg_dataprep_h5 mg_core)
mg_use_torch(mg_trainer_base_lm)
