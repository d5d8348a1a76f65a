#pragma once
// Tiny worlds for the generate tests, built on disk the way a run has them: a random
// LLaMA in the HF layout whose vocabulary is the real LLaMA tokenizer's (fixture, 32000
// pieces) or a small BPE trained here, and a random VQ-VAE saved with the reference
// names. Nothing is trained: constrained decoding must hold for any weights.
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/generate/generate.h"
#include "trainer/llama/llama.h"
#include "trainer/vqvae/vqvae_options.h"

namespace mg::test {

// Codebook of the tiny VQ-VAE: 300 makes the grammar's "< codebook" limit bite at two
// and three digits (29x allowed, 30x not).
constexpr int kTinyCodebook = 300;

// A 2-layer LLaMA with the given vocabulary and hidden size (MHA, 2 heads, tied head).
LlamaConfig tiny_llama_config(int64_t vocab, int64_t hidden);
// The LLaMA tokenizer fixture (read in place).
std::string llama_tokenizer_path();
// Trains a small BPE (digits split, byte fallback) on caption-like sentences with code
// lists; returns the .model path.
std::string train_small_bpe(const std::string& dir);

VqvaeModelOptions tiny_vqvae_options();
// Random VQ-VAE for HumanML3D features (263), written with save_reference_weights.
void write_tiny_vqvae(const std::string& path, const VqvaeModelOptions& o, uint64_t seed);

// Everything a GenerateJob needs, under `dir`: model/ (random LLaMA, vocabulary of
// `tokenizer`), vqvae.safetensors, the HumanML3D Mean/Std fixture as statistics.
struct TinyWorld {
  std::string dir, model_dir, tokenizer, vqvae;
  LlamaConfig config;
  VqvaeModelOptions vq;
  std::vector<float> mean, std;
};
TinyWorld make_tiny_world(const std::string& dir, const std::string& tokenizer, int64_t hidden,
                          uint64_t seed);

// A job on `w` writing to <w.dir>/out: float32 compute, CPU, no adapter, small renders.
GenerateJob tiny_job(const TinyWorld& w);

// n prompts over the five tasks with short captions and valid condition codes; prompt i
// samples from stream i (seed_key).
std::vector<PromptSpec> mixed_prompts(int64_t n);

}  // namespace mg::test
