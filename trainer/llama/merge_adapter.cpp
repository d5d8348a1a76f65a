#include "trainer/llama/merge_adapter.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <set>

#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/error.h"
#include "core/strings.h"
#include "trainer/llama/llama_model.h"
#include "trainer/llama/peft_adapter.h"

namespace mg {
namespace fs = std::filesystem;
namespace {

// The base's dtype and, when it is sharded, which file holds each tensor.
MergedLayout layout_of_base(const std::string& base) {
  const WeightSet weights = WeightSet::open_dir(base);
  MergedLayout layout;
  layout.dtype = weights.get("model.embed_tokens.weight").dtype;
  if (weights.files().size() > 1)
    for (const auto& name : weights.names()) layout.shard_of[name] = file_name_of(weights.file_of(weights.get(name)));
  layout.metadata["motiongpt_version"] = build_version();
  return layout;
}

// tokenizer.model (required: generation needs it) and the small files of the base that
// describe tokens and generation (copied when present).
void copy_tokenizer_files(const MergeJob& job, const std::string& dir) {
  const std::string tokenizer = job.model.tokenizer.empty() ? job.model.dir + "/tokenizer.model" : job.model.tokenizer;
  if (!fs::is_regular_file(tokenizer))
    throw bad_input("no tokenizer.model to put beside the merged weights").file(tokenizer)
        .hint("set model.tokenizer to the SentencePiece model of the base");
  std::vector<std::pair<std::string, std::string>> copies = {{tokenizer, "tokenizer.model"}};
  for (const char* f : {"tokenizer.json", "tokenizer_config.json", "special_tokens_map.json", "generation_config.json"})
    if (fs::is_regular_file(job.model.dir + "/" + f)) copies.emplace_back(job.model.dir + "/" + f, f);
  for (const auto& [from, name] : copies) {
    std::error_code ec;
    fs::copy_file(from, dir + "/" + name, fs::copy_options::overwrite_existing, ec);
    if (ec) throw bad_input("cannot copy " + from + ": " + ec.message()).file(dir + "/" + name);
    fsync_path(dir + "/" + name);
  }
}

}  // namespace

MergeResult merge_adapter(const MergeJob& job) {
  std::error_code ec;
  if (fs::exists(job.output_dir, ec))
    throw bad_input("already exists").file(job.output_dir).hint("remove it or choose another --output");
  if (!fs::is_directory(job.adapter_dir, ec))
    throw bad_input("no adapter folder").file(job.adapter_dir)
        .hint("run `motiongpt finetune` first, or give --adapter DIR");
  const MergedLayout layout = layout_of_base(job.model.dir);
  LoraOptions lora;
  lora.init_adapter = job.adapter_dir;
  // A merged model is written from the base as stored: int8 codes would merge a
  // quantized copy (a memory mode for training, docs/method.md#memory-modes).
  ModelOptions model = job.model;
  if (model.weights_dtype == "int8") {
    spdlog::info("merge: model.weights_dtype int8 is a training memory mode; merging onto the weights as stored");
    model.weights_dtype = "auto";
  }
  const LoadedLlama m = load_llama(job.model.dir, model, &lora, job.device);

  const std::string partial = partial_path(job.output_dir);
  fs::remove_all(partial, ec);
  save_merged(partial, *m.model, layout);
  copy_tokenizer_files(job, partial);
  fsync_path(partial);
  fs::rename(partial, job.output_dir, ec);
  if (ec) throw bad_input("cannot rename " + partial + ": " + ec.message()).file(job.output_dir);
  const auto parent = fs::path(job.output_dir).parent_path();
  fsync_path(parent.empty() ? "." : parent.string());

  MergeResult r;
  m.model->export_weights([&](const std::string&) { ++r.tensors; return false; });
  std::set<std::string> files;
  for (const auto& [name, file] : layout.shard_of) files.insert(file);
  r.files = files.empty() ? 1 : int64_t(files.size());
  r.dtype = dtype_name(layout.dtype);
  return r;
}

}  // namespace mg
