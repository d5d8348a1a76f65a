// Bad checkpoints, configs and adapters -> mg::Error (BadInput) naming what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "tests/trainer_llama/llama_test_util.h"
#include "trainer/llama/peft_adapter.h"

namespace mg::test {
namespace {
namespace fs = std::filesystem;

// Runs `fn`, expecting a BadInput mg::Error whose text contains every one of `needles`.
template <class F>
void expect_bad_input(F fn, const std::vector<std::string>& needles) {
  try {
    fn();
    ADD_FAILURE() << "no error thrown";
  } catch (const mg::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << "\n  lacks: " << n;
  }
}

// Rewrites one key of <dir>/config.json.
void edit_config(const std::string& dir, const std::string& key, Json value) {
  Json j = Json::parse(read_file(dir + "/config.json"));
  j[key] = std::move(value);
  write_file_atomically(dir + "/config.json", j.dump(2));
}

class LlamaErrors : public ::testing::Test {
 protected:
  void SetUp() override { write_random_llama(dir_, tiny_config(false, false), 5, DType::F32); }
  LoadedLlama load() { return load_llama(dir_, fp_options(), nullptr); }
  TempDir tmp_{"llama_err"};
  std::string dir_ = tmp_ / "m";
};

TEST_F(LlamaErrors, ConfigWithMoreLayersThanWeights) {
  edit_config(dir_, "num_hidden_layers", 3);
  expect_bad_input([&] { load(); }, {"missing tensor model.layers.2.input_layernorm.weight", dir_});
}

TEST_F(LlamaErrors, ConfigWithFewerLayersThanWeights) {
  edit_config(dir_, "num_hidden_layers", 1);
  expect_bad_input([&] { load(); }, {"unexpected tensor model.layers.1.", dir_});
}

TEST_F(LlamaErrors, ConfigShapeDisagreesWithTensor) {
  edit_config(dir_, "intermediate_size", 70);
  expect_bad_input([&] { load(); }, {"mlp.gate_proj.weight", "[72, 32]", "[70, 32]", "config.json"});
}

TEST_F(LlamaErrors, HeadsThatDoNotDivide) {
  edit_config(dir_, "num_key_value_heads", 3);
  expect_bad_input([&] { load(); }, {"config.json", "num_key_value_heads"});
}

TEST_F(LlamaErrors, MalformedAndIncompleteConfig) {
  write_file_atomically(dir_ + "/config.json", "{\"hidden_size\": 32,");
  expect_bad_input([&] { load(); }, {"config.json"});
  write_file_atomically(dir_ + "/config.json", "{\"intermediate_size\": 72}");
  expect_bad_input([&] { load(); }, {"config.json", "hidden_size"});
  write_file_atomically(dir_ + "/config.json", llama_config_json(tiny_config(false, false)));
  edit_config(dir_, "rope_scaling", Json::parse(R"({"type":"linear","factor":2.0})"));
  expect_bad_input([&] { load(); }, {"rope_scaling"});
}

TEST_F(LlamaErrors, MissingShardAndTruncatedFile) {
  const std::string sharded = tmp_ / "sharded";
  write_random_llama(sharded, tiny_config(false, false), 5, DType::F32, 20000);
  ASSERT_TRUE(fs::exists(sharded + "/model.safetensors.index.json"));
  {  // the sharded copy holds the same weights as the single file
    LoadedLlama a = load(), b = load_llama(sharded, fp_options(), nullptr);
    torch::NoGradGuard g;
    torch::Tensor t = torch::tensor({{1, 2, 3}}, torch::kInt64);
    EXPECT_TRUE(torch::equal(a.model->forward(t), b.model->forward(t)));
  }
  std::string victim;
  for (const auto& e : fs::directory_iterator(sharded))
    if (e.path().filename().string().rfind("model-00002-of-", 0) == 0) victim = e.path().string();
  ASSERT_FALSE(victim.empty());
  fs::remove(victim);
  expect_bad_input([&] { load_llama(sharded, fp_options(), nullptr); }, {"missing shard", "model-00002-of-"});

  fs::resize_file(dir_ + "/model.safetensors", fs::file_size(dir_ + "/model.safetensors") / 2);
  expect_bad_input([&] { load(); }, {"model.safetensors"});
  fs::remove(dir_ + "/model.safetensors");
  expect_bad_input([&] { load(); }, {"no model weights"});
}

TEST_F(LlamaErrors, BadRuntimeArguments) {
  ModelOptions m = fp_options();
  m.compute_dtype = "int8";
  expect_bad_input([&] { load_llama(dir_, m, nullptr); }, {"model.compute_dtype"});
  expect_bad_input([&] { load_llama(dir_, fp_options(), nullptr, "tpu"); }, {"run.device"});
  LoraOptions lo;
  lo.targets = {"q_proj", "qkv"};
  expect_bad_input([&] { load_llama(dir_, fp_options(), &lo); }, {"lora.targets", "qkv"});
  LoadedLlama ok = load();
  torch::NoGradGuard g;
  expect_bad_input([&] { ok.model->forward(torch::tensor({{1, 97}}, torch::kInt64)); }, {"token id 97"});
  expect_bad_input([&] { ok.model->forward(torch::tensor({{1, 2}}, torch::kInt64), torch::tensor({3})); },
                   {"lengths"});
}

TEST_F(LlamaErrors, AdapterThatDoesNotFit) {
  LoraOptions lo;
  lo.rank = 4;
  LoadedLlama m = load_llama(dir_, fp_options(), &lo);
  const std::string ad = tmp_ / "adapter";
  save_peft_adapter(ad, *m.model, lo, "base");
  LoraOptions other;
  other.rank = 8;
  LoadedLlama m8 = load_llama(dir_, fp_options(), &other);
  expect_bad_input([&] { load_peft_adapter(ad, *m8.model); }, {"adapter_config.json", "r 4"});

  // an extra tensor the model has no slot for: strict accounting refuses it
  auto file = SafetensorsFile::open(ad + "/adapter_model.safetensors");
  SafetensorsWriter w;
  for (const TensorView& v : file->tensors()) w.add(v.name, v.dtype, v.shape, v.data, v.nbytes);
  const float extra[4] = {1, 2, 3, 4};
  w.add("base_model.model.model.layers.0.self_attn.k_proj.lora_A.weight", DType::F32, {1, 4}, extra, sizeof extra);
  const std::string bad = tmp_ / "bad_adapter";
  make_dirs(bad);
  w.write(bad + "/adapter_model.safetensors");
  fs::copy_file(ad + "/adapter_config.json", bad + "/adapter_config.json");
  LoadedLlama fresh = load();
  expect_bad_input([&] { load_peft_adapter(bad, *fresh.model); }, {"k_proj.lora_A.weight", "matches no LoRA"});

  Json cfg = Json::parse(read_file(ad + "/adapter_config.json"));
  cfg["use_dora"] = true;
  write_file_atomically(bad + "/adapter_config.json", cfg.dump());
  LoadedLlama fresh2 = load();
  expect_bad_input([&] { load_peft_adapter(bad, *fresh2.model); }, {"use_dora"});
}

}  // namespace
}  // namespace mg::test
