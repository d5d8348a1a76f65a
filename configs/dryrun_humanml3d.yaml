# A HumanML3D-sized dry run of every stage (bench/dryrun/run.sh runs it stage by stage
# and records wall time, peak RSS and output sizes; figures in bench/README.md): the
# paper's data sizes and model shapes where a 2-core machine allows, the step counts
# cut to what shows each stage's per-item cost. Not a model anyone should use.
run:
  name: dryrun-humanml3d
  work_dir: runs/dryrun
  seed: 1234
  device: cpu

data:
  source: synthetic
  mirror: true               # 1,462 x 10 families + their mirrors: 29,240 clips, about
  stats: dataset             # HumanML3D's 29,228 with mirrors
  synthetic:
    clips_per_family: 1462
    val_fraction: 0.15       # HumanML3D's test share (4,384 of 29,228); val gets as many
    framing: 0.75

evaluator_train:             # the T2M evaluator's sizes (the defaults), a few steps
  enabled: true
  ranks: 2
  movement_steps: 100
  steps: 100
  global_batch: 32
  micro_batch: 16
  val_every: 50
  checkpoint_every: 100

vqvae:                       # the paper's VQ-VAE (512 codes x 512, width 512, depth 3)
  train:
    steps: 200
    batch: 32
    window: 64
    warmup_steps: 20
    milestones: [150]
    log_every: 20
    val_every: 100
    checkpoint_every: 100

instruct:                    # tokenizer: the LLaMA tokenizer (run.sh sets it)
  tasks: [t2m, init, last, key]
  splits: [train, val]

base_lm:                     # a random d512 8-layer LLaMA around the LLaMA tokenizer
  create: true
  hidden_size: 512
  intermediate_size: 1376
  layers: 8
  heads: 8
  kv_heads: 8

model:
  dir: base_lm
  compute_dtype: float32

lora:                        # the paper's adapter
  rank: 64
  alpha: 16
  dropout: 0.05
  targets: [q_proj, v_proj]

finetune:
  ranks: 2
  steps: 300                 # a few hundred steps of the paper-size adapter
  global_batch: 8
  micro_batch: 4
  lr: 3.0e-3
  warmup_steps: 10
  val_every: 50
  val_examples: 32
  log_every: 10
  checkpoint_every: 50

generate:
  samples_per_task: 2
  render_size: 320

evaluate:
  ranks: 2
  evaluator: evaluator
  max_items: 500             # a 500-item subset of the test motions: 1,000 answers
  tasks: [init]
  repeats: 1
  mm_texts: 0
