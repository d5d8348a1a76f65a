// `motiongpt merge`: the merged Hugging Face folder gives the logits of the base with the
// adapter, loads with the project's own loader, and follows the base's layout (dtype,
// shards); a second merge into the same folder is refused.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/json.h"
#include "tests/pipeline_cli/cli_test_util.h"
#include "tests/trainer_llama/llama_test_util.h"
#include "trainer/llama/peft_adapter.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

class CliMerge : public ::testing::Test {
 protected:
  // A tiny base in `dtype` (sharded when shard_bytes > 0), a random adapter on every
  // projection, and a config naming them; returns the config's path.
  std::string make_run(DType dtype, uint64_t shard_bytes) {
    write_random_llama(dir_ / "base", test::tiny_config(true, false), 21, dtype, shard_bytes);
    write_file_atomically(dir_ / "base/tokenizer.model", "stand-in tokenizer bytes");
    write_file_atomically(dir_ / "base/generation_config.json", "{\"bos_token_id\": 1}\n");
    LoraOptions lo;
    lo.rank = 4;
    lo.alpha = 8;
    lo.dropout = 0.0;  // the reference forward below runs in training mode
    lo.targets = {"q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj"};
    LoadedLlama m = load_llama(dir_ / "base", test::fp_options(), &lo);
    test::randomize_lora_b(*m.model, 5);
    save_peft_adapter(dir_ / "adapter", *m.model, lo, "tiny");
    const std::string cfg = dir_ / "run.yaml";
    write_file_atomically(cfg, "run:\n  work_dir: " + dir_.path() + "\nmodel:\n  dir: base\n");
    return cfg;
  }
  test::CommandResult merge(const std::string& cfg, const std::string& flags) {
    return test::motiongpt_in(dir_.path(), "merge " + cfg + " " + flags);
  }
  // Logits of the merged folder and of the base + adapter on the same batch.
  void expect_same_logits(const std::string& merged) {
    auto [tokens, lengths] = test::pad_batch(test::token_rows({7, 4, 9}, 97, 2));
    LoraOptions from_adapter;
    from_adapter.init_adapter = dir_ / "adapter";
    LoadedLlama adapted = load_llama(dir_ / "base", test::fp_options(), &from_adapter);
    LoadedLlama base = load_llama(dir_ / "base", test::fp_options(), nullptr);
    LoadedLlama m = load_llama(merged, test::fp_options(), nullptr);
    torch::NoGradGuard g;
    const torch::Tensor want = adapted.model->forward(tokens, lengths);
    EXPECT_GT(test::rel_err(base.model->forward(tokens, lengths), want), 1e-3) << "the adapter should matter";
    EXPECT_LT(test::rel_err(m.model->forward(tokens, lengths), want), 1e-5);
  }
  test::TempDir dir_{"cli_merge"};
};

TEST_F(CliMerge, MergedFolderGivesTheAdaptedLogits) {
  const std::string cfg = make_run(DType::F32, 0);
  auto r = merge(cfg, "--adapter adapter --output merged");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_logits(dir_ / "merged");
  EXPECT_EQ(read_file(dir_ / "merged/tokenizer.model"), "stand-in tokenizer bytes");
  EXPECT_TRUE(fs::exists(dir_ / "merged/generation_config.json"));
  EXPECT_FALSE(fs::exists(dir_ / "merged/model.safetensors.index.json"));
  EXPECT_FALSE(fs::exists(dir_ / "merged.partial"));
  auto weights = SafetensorsFile::open(dir_ / "merged/model.safetensors");
  EXPECT_EQ(weights->metadata().at("motiongpt_version"), build_version());
  EXPECT_EQ(read_llama_config(dir_ / "merged").torch_dtype, "float32");

  auto again = merge(cfg, "--adapter adapter --output merged");
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("already exists"), std::string::npos) << again.output;

  // int8 is a training memory mode: the merge is made from the weights as stored.
  auto int8 = merge(cfg, "--adapter adapter --output merged_int8 --set model.weights_dtype=int8");
  ASSERT_EQ(int8.exit_code, 0) << int8.output;
  expect_same_logits(dir_ / "merged_int8");
}

TEST_F(CliMerge, ShardedBaseGivesTheSameShards) {
  const std::string cfg = make_run(DType::F32, 40000);
  const Json base_index = Json::parse(read_file(dir_ / "base/model.safetensors.index.json"));
  ASSERT_GT(base_index.at("weight_map").size(), 1u);
  auto r = merge(cfg, "--adapter adapter --output merged");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json index = Json::parse(read_file(dir_ / "merged/model.safetensors.index.json"));
  EXPECT_EQ(index.at("weight_map").dump(), base_index.at("weight_map").dump());
  EXPECT_EQ(index.at("metadata").at("total_size").as_int(), base_index.at("metadata").at("total_size").as_int());
  expect_same_logits(dir_ / "merged");
}

TEST_F(CliMerge, KeepsTheBaseDtypeAndDefaultsToTheFinetuneFolders) {
  const std::string cfg = make_run(DType::BF16, 0);
  // No --adapter: <work_dir>/<finetune.output>/adapter, which this run does not have.
  auto missing = merge(cfg, "");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find(dir_ / "finetune/adapter"), std::string::npos) << missing.output;
  fs::create_directories(dir_ / "finetune");
  fs::rename(dir_ / "adapter", dir_ / "finetune/adapter");
  auto r = merge(cfg, "");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto weights = SafetensorsFile::open(dir_ / "finetune/merged/model.safetensors");
  for (const TensorView& v : weights->tensors()) EXPECT_EQ(v.dtype, DType::BF16) << v.name;
  EXPECT_EQ(read_llama_config(dir_ / "finetune/merged").torch_dtype, "bfloat16");
}

}  // namespace
}  // namespace mg
