// LLaMA logits against an independent PyTorch implementation of HF's math
// (hf_llama_oracle.py, float64, one unpadded sequence at a time). The oracle also
// writes the model files by hand, so the loader is checked against a foreign writer.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/json.h"
#include "dataprep/npy/npy.h"
#include "tests/trainer_llama/llama_test_util.h"
#include "trainer/llama/peft_adapter.h"

namespace mg::test {
namespace {

std::string ids_json(const std::vector<std::vector<int64_t>>& rows) {
  Json j = Json::array();
  for (const auto& r : rows) {
    Json row = Json::array();
    for (int64_t id : r) row.push_back(id);
    j.push_back(row);
  }
  return j.dump();
}

void oracle(const std::string& args) {
  CommandResult r = run_command(python_exe() + " " + oracle_script() + " " + args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

torch::Tensor oracle_logits(const std::string& prefix, size_t i) {
  std::vector<int64_t> shape;
  std::vector<float> v = read_npy_f32(prefix + std::to_string(i) + ".npy", &shape);
  return torch::from_blob(v.data(), shape, torch::kFloat32).clone();
}

struct OracleCase {
  const char* name;
  const char* config;  // config.json as the oracle writes it
  const char* dtype;   // F32 | BF16
};

const OracleCase kCases[] = {
    {"mha_untied_f32",
     R"({"hidden_size":32,"intermediate_size":72,"num_hidden_layers":2,"num_attention_heads":4,)"
     R"("vocab_size":97,"rms_norm_eps":1e-5,"tie_word_embeddings":false})", "F32"},
    {"gqa_tied_f32_nested_rope",
     R"({"hidden_size":48,"intermediate_size":80,"num_hidden_layers":2,"num_attention_heads":6,)"
     R"("num_key_value_heads":2,"vocab_size":101,"rms_norm_eps":1e-6,"tie_word_embeddings":true,)"
     R"("rope_parameters":{"rope_theta":500000.0,"rope_type":"default"}})", "F32"},
    {"gqa_untied_bf16_explicit_head_dim",
     R"({"hidden_size":32,"intermediate_size":64,"num_hidden_layers":3,"num_attention_heads":4,)"
     R"("num_key_value_heads":1,"head_dim":16,"vocab_size":89,"rms_norm_eps":1e-5,"rope_theta":10000.0})", "BF16"},
    {"mha_tied_bf16",
     R"({"hidden_size":32,"intermediate_size":48,"num_hidden_layers":2,"num_attention_heads":2,)"
     R"("vocab_size":97,"rms_norm_eps":1e-6,"tie_word_embeddings":true,"rope_theta":1000.0})", "BF16"},
};

// One oracle job: make the model folder `dir`, then reference logits <out><i>.npy.
Json oracle_job(const std::string& dir, const std::string& config, const std::string& dtype, int64_t seed,
                const std::vector<std::vector<int64_t>>& rows, const std::string& out) {
  Json job = Json::object();
  job["dir"] = dir;
  job["config"] = Json::parse(config);
  job["dtype"] = dtype;
  job["seed"] = seed;
  job["ids"] = Json::parse(ids_json(rows));
  job["out"] = out;
  return job;
}

// Runs the oracle once for all jobs (one interpreter start: importing torch is slow).
void oracle_cases(const TempDir& tmp, const Json& jobs) {
  write_file_atomically(tmp / "jobs.json", jobs.dump());
  oracle("cases " + tmp / "jobs.json");
}

// Several configs (GQA and not, tied and untied, F32 and BF16 files, nested rope_theta,
// explicit head_dim): batched right-padded C++ logits == per-sequence oracle logits.
TEST(LlamaOracle, BatchedRightPaddedLogitsMatch) {
  MG_REQUIRE_PYTHON("torch,numpy");
  TempDir tmp("llama_oracle");
  std::vector<std::vector<std::vector<int64_t>>> rows;
  Json jobs = Json::array();
  for (const auto& c : kCases) {
    rows.push_back(token_rows({7, 3, 5}, Json::parse(c.config).at("vocab_size").as_int(), 1));
    jobs.push_back(oracle_job(tmp / c.name, c.config, c.dtype, 7, rows.back(), tmp / (std::string(c.name) + "_ref")));
  }
  oracle_cases(tmp, jobs);
  for (size_t k = 0; k < std::size(kCases); ++k) {
    LoadedLlama m = load_llama(tmp / kCases[k].name, fp_options(), nullptr);
    auto [tokens, lengths] = pad_batch(rows[k]);
    torch::NoGradGuard g;
    torch::Tensor logits = m.model->forward(tokens, lengths);
    ASSERT_EQ(logits.scalar_type(), torch::kFloat32);
    for (size_t b = 0; b < rows[k].size(); ++b) {
      torch::Tensor want = oracle_logits(tmp / (std::string(kCases[k].name) + "_ref"), b);
      torch::Tensor got = logits[b].narrow(0, 0, int64_t(rows[k][b].size()));
      EXPECT_LT(rel_err(got, want), 1e-4) << kCases[k].name << " row " << b;
    }
  }
}

// A PEFT adapter written by the C++ side, applied by the oracle as W + alpha/r * B A:
// checks PEFT's tensor names, shapes, scaling and the LoRA branch math at once. The
// model is written by the C++ writer here, so the oracle's reader checks that writer.
TEST(LlamaOracleLora, PeftAdapterMatchesOracleMerge) {
  MG_REQUIRE_PYTHON("torch,numpy");
  TempDir tmp("llama_oracle_lora");
  const std::string dir = tmp / "model";
  LlamaConfig c = tiny_config(true, false);
  c.vocab_size = 61;
  write_random_llama(dir, c, 3, DType::F32);
  LoraOptions lo;
  lo.rank = 4;
  lo.alpha = 8;
  lo.dropout = 0.0;
  lo.targets = {"q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj"};
  LoadedLlama m = load_llama(dir, fp_options(), &lo);
  randomize_lora_b(*m.model, 5);
  save_peft_adapter(tmp / "adapter", *m.model, lo, "tiny");
  const auto rows = token_rows({6, 2}, m.config.vocab_size, 2);
  oracle("logits " + dir + " '" + ids_json(rows) + "' " + tmp / "ref " + tmp / "adapter");
  auto [tokens, lengths] = pad_batch(rows);
  torch::NoGradGuard g;
  m.model->eval();
  torch::Tensor logits = m.model->forward(tokens, lengths);
  for (size_t b = 0; b < rows.size(); ++b)
    EXPECT_LT(rel_err(logits[b].narrow(0, 0, int64_t(rows[b].size())), oracle_logits(tmp / "ref", b)), 1e-4);
}

// `motiongpt lm` end to end: the .npy it writes is the oracle's logits, and the greedy
// continuation equals argmax decoding by repeated full forwards (no KV cache).
TEST(LmCommand, WritesOracleLogitsAndGreedyContinuation) {
  MG_REQUIRE_PYTHON("torch,numpy");
  TempDir tmp("llama_lm_cli");
  const std::string dir = tmp / "model";
  oracle_cases(tmp, Json(Json::Array{oracle_job(dir, R"({"hidden_size":32,"intermediate_size":64,"num_hidden_layers":2,)"
                                                  R"("num_attention_heads":4,"num_key_value_heads":2,"vocab_size":50})",
                                                  "F32", 11, {{1, 7, 3, 9}}, tmp / "ref")}));
  CommandResult r = run_command(motiongpt_bin() + " lm --model " + dir + " --ids 1,7,3,9 --out " +
                                tmp / "logits.npy" + " --greedy 6");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<int64_t> shape;
  std::vector<float> v = read_npy_f32(tmp / "logits.npy", &shape);
  ASSERT_EQ(shape, (std::vector<int64_t>{4, 50}));
  EXPECT_LT(rel_err(torch::from_blob(v.data(), shape, torch::kFloat32), oracle_logits(tmp / "ref", 0)), 1e-4);

  LoadedLlama m = load_llama(dir, fp_options(), nullptr);
  torch::NoGradGuard g;
  std::vector<int64_t> seq = {1, 7, 3, 9};
  std::string want = "greedy ids:";
  for (int i = 0; i < 6; ++i) {
    torch::Tensor l = m.model->forward(torch::tensor(seq, torch::kInt64).view({1, -1}));
    seq.push_back(l[0][-1].argmax().item<int64_t>());
    want += " " + std::to_string(seq.back());
    if (seq.back() == m.config.eos_token_id) break;
  }
  EXPECT_NE(r.output.find(want), std::string::npos) << r.output << "\nexpected: " << want;

  CommandResult bad = run_command(motiongpt_bin() + " lm --model " + dir + " --ids 1,x --out " + tmp / "b.npy");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--ids"), std::string::npos) << bad.output;
}

TEST(LmCommand, TextPromptUsesTokenizer) {
  MG_REQUIRE_FIXTURES();
  TempDir tmp("llama_lm_text");
  LlamaConfig c = tiny_config(false, true);
  c.vocab_size = 32000;  // the LLaMA tokenizer's
  write_random_llama(tmp / "model", c, 4, DType::F32);
  CommandResult r = run_command(motiongpt_bin() + " lm --model " + tmp / "model" + " --tokenizer " +
                                fixture("llama/tokenizer.model") + " --text 'a person walks' --out " +
                                tmp / "l.npy --greedy 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("greedy text:"), std::string::npos) << r.output;
  std::vector<int64_t> shape;
  read_npy_f32(tmp / "l.npy", &shape);
  ASSERT_EQ(shape.size(), 2u);
  EXPECT_GE(shape[0], 4);  // BOS + at least three pieces
  EXPECT_EQ(shape[1], 32000);
}

}  // namespace
}  // namespace mg::test
