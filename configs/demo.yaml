# The embedded default: the whole pipeline on bundled synthetic data with small models,
# sized for a 2-core machine (`motiongpt pipeline run` without a file runs this) and
# measured end to end: a trained evaluator, FID / R-Precision against real and
# random-code motions, and pose conditions against text-only prompts.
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
    clips_per_family: 80     # 600 train / 100 val / 100 test clips
    val_fraction: 0.125
    framing: 0.75            # uncaptioned idle lead-in and tail: conditions carry information

evaluator_train:             # no released evaluator fits the demo data: train one
  enabled: true
  ranks: 2
  word_dim: 64               # demo size; the T2M evaluator's is 300 / 512 / 1024 / 512
  text_hidden: 128
  movement_hidden: 128
  movement_latent: 128
  motion_hidden: 128
  embedding: 128
  movement_steps: 600
  movement_lr: 1.0e-3
  steps: 1200
  lr: 1.0e-3
  global_batch: 32
  micro_batch: 16
  val_every: 300
  checkpoint_every: 600

vqvae:
  model:                     # demo size; the paper's is 512 codes x 512, width 512, depth 3
    nb_code: 256
    code_dim: 128
    width: 128
    depth: 2
  train:
    steps: 1200
    conv_algorithm: winograd # not auto: the demo's numbers must not depend on a timing taken on
                             # the machine (the two paths round differently)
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
  tokenizer_vocab_size: 1024
  tokenizer_code_pieces: true  # one piece per code: copying a condition is copying a token
  tasks: [t2m, init, last, key, inbetween, predict, predict_notext, inbetween_notext, m2t]  # all of them
  reversed_tasks: [last]     # last answers run from the last code back: the small model then
                             # copies the condition first, as for init (docs/method.md#answer-layouts)
  key_answer: keys_then_motion  # key answers list the keys (copying the prompt's list, which the
                             # pretrained base does), then the motion with each key written where
                             # it falls, after a ';' (docs/method.md#answer-layouts)
  captions: one_per_task

base_lm:
  create: true               # no weights ship: a small LLaMA in the HF layout,
  hidden_size: 128           # pretrained here on the train captions and code lists
  intermediate_size: 352
  layers: 2                  # copies by content within the budget and places keys best (docs/method.md#the-demos-base-model)
  heads: 4
  kv_heads: 2
  pretrain_steps: 3000       # copying forms around step 1000-1500 (logged as it trains)
  pretrain_copy_share: 0.5   # half the documents are copies of random codes
  ranks: 2                   # pretrains on both cores under mpirun, as finetune does (bench/README.md#base-lm-2-ranks-against-1)

model:
  dir: base_lm
  compute_dtype: float32

lora:                        # every projection of the small base
  rank: 32
  alpha: 64
  targets: [q_proj, k_proj, v_proj, o_proj, gate_proj, up_proj, down_proj]

finetune:
  ranks: 2                   # pipeline run re-launches finetune under mpirun -np 2
  steps: 4800               # nine tasks; key codes in >= 90% of answers on 3 seeds (docs/method.md#key-conditions-on-the-demo)
  global_batch: 16
  micro_batch: 8
  warmup_steps: 60
  answer_noise: 0.5          # T2M-GPT's pkeep 0.5, the key list kept clean (docs/method.md#answer-noise)
  key_list_weight: 5         # the key list's few tokens count 5 times (docs/method.md#key-list-weight)
  schedule: cosine
  min_lr: 3.0e-4
  val_every: 200
  val_examples: 128
  log_every: 50
  checkpoint_every: 400

generate:
  tasks: [t2m, init, last, key, inbetween, predict, predict_notext, inbetween_notext, m2t]
  samples_per_task: 1
  render_size: 320
  temperature: 0.5           # the reference's 0.8 is LLaMA-13B's; sharper sampling follows the
                             # text better here (text-only R-Precision top-3 0.43 vs 0.34 at r16)
  key_candidates: 16         # key prompts: keep the best of 16 answers by the VQ-VAE's round trip
                             # (docs/method.md#key-candidates; seed 1234 closes 51% of the gap, 47% with 8)
  batch_size: 64             # rows decoded at once: the same answers as 16, evaluate 116 s instead of 132

evaluate:
  ranks: 2                   # the ranks share the prompts; the report is the one of 1 rank
  evaluator: evaluator       # the folder evaluator-train wrote
  repeats: 5
  max_items: 64              # of the 100 test motions, for time
  tasks: [init, last, key, inbetween, predict, predict_notext, inbetween_notext, m2t]
  mm_texts: 16
  mm_generations: 10
