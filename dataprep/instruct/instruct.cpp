#include "dataprep/instruct/instruct.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/h5/instructions_file.h"
#include "dataprep/instruct/answer_layout.h"
#include "dataprep/instruct/instruct_inputs.h"
#include "dataprep/instruct/instruction_builder.h"
#include "dataprep/tokenizer/tokenizer.h"

namespace mg {
namespace {

TokenizerTrainOptions demo_tokenizer_options(const InstructOptions& o, int64_t codebook_size) {
  TokenizerTrainOptions t;
  t.vocab_size = o.tokenizer_vocab_size;
  // Every code of a list one token: "c" where a list starts, ",c" after a code, so a
  // copied list is a copied token sequence (docs/method.md#demo-tokenizer).
  if (o.tokenizer_code_pieces) t.whole_pieces = code_pieces(codebook_size);
  // Key-list answers (keys_first, keys_then_motion) separate their runs with ';', which
  // the captions may never show.
  if (AnswerLayouts(o).any_key_list()) t.whole_pieces.push_back(";");
  return t;
}

// The tokenizer to build with: the configured model, or (train_tokenizer) a BPE model
// trained on this data and written to `model_path` first.
Tokenizer open_tokenizer(const InstructInputs& in, const InstructOptions& o,
                         const std::string& model_path) {
  if (o.train_tokenizer) {
    std::string prefix = model_path;
    if (prefix.size() > 6 && prefix.compare(prefix.size() - 6, 6, ".model") == 0)
      prefix.resize(prefix.size() - 6);
    else
      throw bad_input("a trained tokenizer's path must end in .model").field("instruct.tokenizer");
    spdlog::info("instruct: training a {}-piece BPE tokenizer -> {}", o.tokenizer_vocab_size, model_path);
    train_tokenizer(tokenizer_corpus(in, o), prefix, demo_tokenizer_options(o, in.codes.codebook_size));
  }
  return Tokenizer(model_path);
}

void check_not_empty(const std::string& split, const SplitStats& s, const InstructPaths& paths) {
  if (s.kept() > 0) return;
  throw bad_input("split '" + split + "' has no examples: " + std::to_string(s.sequences) +
                  " sequences, " + std::to_string(s.sequences_without_caption) +
                  " without a usable caption, " + std::to_string(s.dropped()) +
                  " examples over max_seq_len")
      .file(paths.codes)
      .field("/splits/" + split)
      .hint("check the captions of motions.h5, instruct.min_span_codes and instruct.max_seq_len");
}

}  // namespace

InstructReport run_instruct(const InstructOptions& o, const InstructPaths& paths, uint64_t seed,
                            int threads, const std::string& config_yaml) {
  const InstructInputs in = load_instruct_inputs(o, paths);
  const Tokenizer tokenizer = open_tokenizer(in, o, paths.tokenizer);
  const InstructionBuilder builder(in.codes, in.captions, in.pairing, tokenizer, o, seed);

  InstructionsFile file;
  file.tokenizer_sha256 = tokenizer.sha256();
  file.codes_sha256 = in.codes_sha256;
  file.motions_sha256 = in.motions_sha256;
  file.config_yaml = config_yaml;
  file.template_version = kTemplateVersion;
  file.seed = int64_t(seed);
  file.max_seq_len = o.max_seq_len;
  file.bos_id = tokenizer.bos_id();
  file.eos_id = tokenizer.eos_id();
  file.vocab_size = tokenizer.vocab_size();

  InstructReport report;
  report.stats.short_span_captions = in.pairing.short_span;
  report.stats.empty_captions = in.pairing.empty_text;
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& split : o.splits) {
    SplitStats& s = report.stats.splits[split];
    file.splits[split] = builder.build(split, threads, s);
    check_not_empty(split, s, paths);
    report.examples += s.kept();
  }
  report.stats.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.examples_per_s = report.stats.elapsed_s > 0 ? double(report.examples) / report.stats.elapsed_s : 0;

  write_instructions(paths.output, file);
  report.stats_path = stats_path_for(paths.output);
  write_file_atomically(report.stats_path, stats_json(report.stats, file).dump(2) + "\n");
  log_stats(report.stats, file);
  spdlog::info("instruct: {} examples in {:.2f} s ({:.0f} examples/s) -> {}", report.examples,
               report.stats.elapsed_s, report.examples_per_s, paths.output);
  return report;
}

std::string preview_instruct(const InstructOptions& o, const InstructPaths& paths, uint64_t seed,
                             int64_t count) {
  const InstructInputs in = load_instruct_inputs(o, paths);
  std::string model = paths.tokenizer;
  std::filesystem::path scratch;
  if (o.train_tokenizer) {
    scratch = std::filesystem::temp_directory_path() / ("mg-instruct-show-" + std::to_string(::getpid()));
    std::filesystem::create_directories(scratch);
    model = (scratch / "tokenizer.model").string();
  }
  std::ostringstream out;
  try {
    const Tokenizer tokenizer = open_tokenizer(in, o, model);
    const InstructionBuilder builder(in.codes, in.captions, in.pairing, tokenizer, o, seed);
    const std::string& split = o.splits.front();
    const auto examples = builder.preview(split, count);
    for (size_t i = 0; i < examples.size(); ++i) {
      const PreviewExample& e = examples[i];
      const int total = int(e.tokens.tokens.size());
      out << "=== example " << i + 1 << "/" << examples.size() << ": split " << split << ", task "
          << task_name(e.plan.task) << ", motion " << in.codes.ids[size_t(e.plan.sequence)]
          << ", caption " << e.plan.slice.caption << ", codes [" << e.plan.slice.begin << ", "
          << e.plan.slice.end << ")\n"
          << e.text.prompt << e.text.answer << "\n"
          << "--- " << total << " tokens = BOS + " << e.tokens.prompt_len - 1 << " prompt + "
          << total - e.tokens.prompt_len - 1 << " answer + EOS\n\n";
    }
  } catch (...) {
    if (!scratch.empty()) std::filesystem::remove_all(scratch);
    throw;
  }
  if (!scratch.empty()) std::filesystem::remove_all(scratch);
  return out.str();
}

}  // namespace mg
