# The embedded default: the whole pipeline on bundled synthetic data with tiny models,
# sized for a 2-core machine (`motiongpt pipeline run` without a file runs this).
# Every key not given keeps its default; `motiongpt config show` prints them all.
run:
  name: demo
  work_dir: runs/demo
  seed: 1234
  device: cpu

data:
  source: synthetic          # procedural: 10 action families, parameters in the captions
  stats: dataset
  synthetic:
    clips_per_family: 24
    val_fraction: 0.1

vqvae:
  model:                     # demo size; the paper's is 512 codes x 512, width 512, depth 3
    nb_code: 256
    code_dim: 128
    width: 128
    depth: 2
  train:
    steps: 1200
    batch: 32
    window: 64
    lr: 5.0e-4
    warmup_steps: 100
    milestones: [1000]
    log_every: 100
    val_every: 400
    checkpoint_every: 400

instruct:
  train_tokenizer: true      # the LLaMA tokenizer can not ship: train a small BPE one
  tokenizer_vocab_size: 512
  tasks: [t2m, init, last, key]
  captions: one_per_task

base_lm:
  create: true               # no weights ship: a small random LLaMA in the HF layout
  hidden_size: 128
  intermediate_size: 352
  layers: 4
  heads: 4
  kv_heads: 2

model:
  dir: base_lm
  compute_dtype: float32

lora:                        # every projection: the base is random, not pretrained
  rank: 16
  alpha: 32
  targets: [q_proj, k_proj, v_proj, o_proj, gate_proj, up_proj, down_proj]

finetune:
  ranks: 2                   # pipeline run re-launches finetune under mpirun -np 2
  steps: 400
  global_batch: 16
  micro_batch: 4
  warmup_steps: 40
  val_every: 100
  val_examples: 64
  log_every: 20
  checkpoint_every: 100

generate:
  tasks: [t2m, init, last, key]
  samples_per_task: 1
  render_size: 320

evaluate:
  max_items: 24
  tasks: [init, last, key]
