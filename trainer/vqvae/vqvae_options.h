#pragma once
// `vqvae:` — the motion VQ-VAE (docs/method.md#vq-vae) and its training.
// Every size is a config value; the defaults are the paper's / T2M-GPT's.
#include <string>
#include <vector>

namespace mg {

// Architecture (docs/method.md#architecture). The feature dimension is not here: training takes it from
// motions.h5 and import / tokenize / decode from the weight file (encoder.model.0).
struct VqvaeModelOptions {
  int nb_code = 512;          // K: codebook entries
  int code_dim = 512;         // D: code / encoder output width (output_emb_width)
  int width = 512;            // channels of the hidden convolutions
  int depth = 3;              // residual blocks per Resnet1D
  int down_t = 2;             // down/up-sampling stages (each x stride_t in time)
  int stride_t = 2;           // temporal stride of each down stage (kernel 2*stride_t)
  int dilation_growth = 3;    // block i has dilation growth^i ...
  bool reverse_dilation = true;  // ... built in reverse order (index 0 = largest), as the reference
  double mu = 0.99;           // EMA decay of the quantizer statistics

  int downsample() const {    // frames per code (4 with the defaults)
    int f = 1;
    for (int i = 0; i < down_t; ++i) f *= stride_t;
    return f;
  }
};

// Training (docs/method.md#vq-vae-training). Step numbers are 1-based optimizer steps.
struct VqvaeTrainOptions {
  int steps = 301000;         // 1000 warm-up + 300000 main iterations (T2M-GPT train_vq.py)
  int batch = 256;            // windows per step
  int window = 64;            // frames per window (a multiple of downsample())
  double lr = 2e-4;
  double beta1 = 0.9, beta2 = 0.99;
  double weight_decay = 0.0;
  double eps = 1e-8;
  int warmup_steps = 1000;    // lr * (s+1) / warmup_steps for s < warmup_steps (LrSchedule)
  std::vector<int> milestones = {201000};  // absolute steps where lr *= gamma
  double gamma = 0.05;
  double commit_weight = 0.02;
  double vel_weight = 0.5;
  // "velocity": SmoothL1 of the frame-to-frame difference of the features (a true
  // velocity term, ours). "ric_positions": the reference's term, SmoothL1 over the
  // root-relative positions slice [4 : 4+3(J-1)] (misnamed "velocity" in T2M-GPT; use it
  // to reproduce the pretrained model).
  std::string vel_loss = "velocity";
  // "winograd": the k3 convolutions train through winograd_conv1d (1.5x fewer
  // multiplications, float32 rounding differs from torch::conv1d's); "direct":
  // torch::conv1d throughout; "auto": winograd where it is faster on this CPU (the
  // per-CPU kernel choice; it does not pay on every CPU). A resume keeps the path its
  // checkpoint records. Evaluation and tokenizing are direct either way.
  std::string conv_algorithm = "auto";
  int log_every = 200;        // metrics.csv row + progress status
  int val_every = 1000;       // validation on the val split (0 = only at the end)
  int val_max_clips = 256;    // val clips used (first ones in split order; 0 = all)
  int checkpoint_every = 1000;
  int keep_checkpoints = 3;
  std::string resume = "auto";       // auto (newest valid checkpoint, if any) | never | <dir>
  bool allow_resume_mismatch = false;  // resume even if the settings differ
};

struct VqvaeOptions {
  VqvaeModelOptions model;
  VqvaeTrainOptions train;
  std::string dir = "vqvae";                        // checkpoints, metrics.csv (under run.work_dir)
  std::string weights = "vqvae/vqvae.safetensors";  // exported / imported weights (reference names)
};

}  // namespace mg
