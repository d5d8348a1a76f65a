#pragma once
// The base-model tests' data: a dataset of 6 motions (4 train, 1 val, 1 test) with a
// caption and 5 codes each (codes 10 i .. 10 i + 4 for motion i), and what the
// pretraining tests start from.
#include <memory>

#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "trainer/base_lm/pretrain_corpus.h"
#include "trainer/llama/llama_model.h"

namespace mg::test {

void tiny_dataset(MotionsFile* m, CodesFile* c);

// tiny_dataset's pretraining corpus (seed 7), the LLaMA tokenizer fixture, and a tiny
// LLaMA config (grouped-query, untied) with its vocabulary. Needs the fixtures.
struct TinyPretrain {
  TinyPretrain();
  PretrainCorpus corpus;
  Tokenizer tokenizer;
  LlamaConfig config;
  // A float32 model of `config` with random_llama_weights(config, 3).
  std::unique_ptr<LlamaModel> model() const;
};

}  // namespace mg::test
