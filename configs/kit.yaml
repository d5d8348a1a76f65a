# KIT-ML (21 joints, 12.5 fps, 251-dim features) with LLaMA-13B. Paths are examples.
run:
  name: kit-13b
  work_dir: runs/kit-13b
  seed: 1234
  device: cuda

data:
  source: kit
  root: /data/KIT-ML           # new_joint_vecs/, texts/, train.txt, val.txt, test.txt
  input: features              # the KIT raw-joint extraction (MMM) is not public
  stats: meta

instruct:
  tokenizer: /models/llama-13b-hf/tokenizer.model

model:
  dir: /models/llama-13b-hf
  compute_dtype: bfloat16

lora:
  rank: 64
  alpha: 16
  targets: [q_proj, v_proj]

finetune:
  steps: 585
  global_batch: 256
  micro_batch: 4

evaluator_train:               # no released KIT evaluator with GloVe here: train one on the data
  enabled: true

evaluate:
  repeats: 20
  evaluator: evaluator         # written by evaluator-train (or by evaluator-import)
