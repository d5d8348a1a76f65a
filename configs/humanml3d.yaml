# HumanML3D with LLaMA-13B, the paper's setting (MotionGPT-13B, Table 1). Paths are
# examples: set data.root and model.dir (or override with --set). Run the data stages
# once, then fine-tune on a cluster (cluster/README.md):
#   motiongpt pipeline run configs/humanml3d.yaml --to instruct
#   sbatch --nodes=4 cluster/slurm/finetune.sbatch configs/humanml3d.yaml
run:
  name: humanml3d-13b
  work_dir: runs/humanml3d-13b
  seed: 1234
  device: cuda

data:
  source: humanml3d
  root: /data/HumanML3D        # joints/, texts/, train.txt, val.txt, test.txt
                               # (no joints/? source: amass makes them from AMASS: README)
  input: joints                # raw (T, 52|22, 3) joints; features: new_joint_vecs/
  mirror: true                 # make the M ids from joints when they are absent
  stats: meta                  # T2M-GPT / MotionGPT normalization (evaluator meta, /25)

vqvae:                         # the paper's VQ-VAE (T2M-GPT): 512 x 512, all defaults
  train:
    steps: 301000
    batch: 256

instruct:
  tokenizer: /models/llama-13b-hf/tokenizer.model
  tasks: [t2m, init, last, key]

model:
  dir: /models/llama-13b-hf    # Hugging Face layout; bf16 weights stay bf16
  weights_dtype: auto
  compute_dtype: bfloat16

lora:                          # paper: r 64, alpha 16, dropout 0.05 on q and v
  rank: 64
  alpha: 16
  dropout: 0.05
  targets: [q_proj, v_proj]

finetune:                      # paper: lr 3e-3, batch 256 in micro-batches of 4
  steps: 585
  global_batch: 256
  micro_batch: 4
  lr: 3.0e-3
  warmup_steps: 100
  weight_decay: 0.01

evaluate:
  repeats: 20                  # the paper's protocol: 20 repeats, MultiModality on
  # The released T2M evaluator, installed once with
  #   motiongpt evaluator-import --weights t2m_evaluator.safetensors \
  #     --mean /data/t2m/Comp_v6_KLD01/meta/mean.npy --std /data/t2m/Comp_v6_KLD01/meta/std.npy \
  #     --glove-vectors /data/glove/our_vab_data.npy --glove-words /data/glove/our_vab_words.txt \
  #     --output runs/humanml3d-13b/evaluator
  evaluator: evaluator         # a folder in the work dir (docs/formats.md)
