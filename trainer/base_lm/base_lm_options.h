#pragma once
// `base_lm:` — a small LLaMA made by the pipeline when no pretrained weights are at hand
// (the demo). No weights ship with the project and none are downloaded, so the demo
// builds a LLaMA in the Hugging Face layout around the tokenizer `instruct` trained and,
// with pretrain_steps, pretrains it as a plain language model on text the dataset
// offers (captions, code lists, repeated lists, lists cut into runs; copies of random codes) — never the
// instructions or a caption paired with its codes: LoRA fine-tuning alone learns the
// task, as in the paper (docs/method.md#the-demos-base-model). With real weights leave create off.
#include <cstdint>
#include <string>

namespace mg {

struct BaseLmOptions {
  bool create = false;          // write a random base model into model.dir
  std::string tokenizer;        // SentencePiece model copied next to it; empty = instruct.tokenizer
  int64_t hidden_size = 128;
  int64_t intermediate_size = 352;
  int64_t layers = 4;
  int64_t heads = 4;
  int64_t kv_heads = 2;         // grouped-query attention, as newer LLaMAs
  int64_t max_positions = 1024;
  int64_t seed = 0;             // 0 = run.seed

  // Pretraining (full-parameter, next-token loss on every token): 0 = a random base.
  int64_t pretrain_steps = 0;
  int pretrain_batch = 32;      // documents per step
  int pretrain_micro_batch = 8;
  double pretrain_lr = 2e-3;    // AdamW, warm-up then cosine to a tenth
  int64_t pretrain_warmup = 50;
  int pretrain_max_len = 256;   // tokens per document (longer ones are cut)
  double pretrain_copy_share = 0;  // share of random-code copy documents (PretrainCorpus)
  std::string motions;          // captions: empty = data.output
  std::string codes;            // code lists: empty = tokenize.output
  // Launch: like finetune, ranks > 1 re-executes under `<mpirun> -np ranks`; the ranks
  // share each step's micro-batches (the same model to float rounding, faster).
  int ranks = 1;
  std::string mpirun = "mpirun";
};

}  // namespace mg
