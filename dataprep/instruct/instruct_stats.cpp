#include "dataprep/instruct/instruct_stats.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace mg {
namespace {

constexpr int64_t kHistogramBin = 32;  // tokens per histogram bin

// Nearest-rank percentile of sorted values.
int64_t percentile(const std::vector<int64_t>& sorted, double p) {
  if (sorted.empty()) return 0;
  size_t rank = size_t(std::ceil(p / 100.0 * double(sorted.size())));
  return sorted[std::clamp<size_t>(rank, 1, sorted.size()) - 1];
}

Json distribution(std::vector<int64_t> v) {
  std::sort(v.begin(), v.end());
  Json d = Json::object();
  int64_t sum = 0;
  for (int64_t x : v) sum += x;
  d["min"] = v.empty() ? int64_t(0) : v.front();
  d["max"] = v.empty() ? int64_t(0) : v.back();
  d["mean"] = v.empty() ? 0.0 : double(sum) / double(v.size());
  d["p50"] = percentile(v, 50);
  d["p90"] = percentile(v, 90);
  d["p99"] = percentile(v, 99);
  d["total"] = sum;
  return d;
}

Json histogram(const std::vector<int64_t>& v) {
  std::vector<int64_t> counts;
  for (int64_t x : v) {
    size_t bin = size_t(x / kHistogramBin);
    if (counts.size() <= bin) counts.resize(bin + 1, 0);
    ++counts[bin];
  }
  Json h = Json::object();
  h["bin_tokens"] = kHistogramBin;
  Json c = Json::array();
  for (int64_t n : counts) c.push_back(n);
  h["counts"] = c;
  return h;
}

Json by_task(const std::array<int64_t, kTaskCount>& counts) {
  Json j = Json::object();
  for (int t = 0; t < kTaskCount; ++t)
    if (counts[t]) j[task_name(TaskKind(t))] = counts[t];
  return j;
}

Json split_json(const SplitStats& s, const InstructionSplit& data) {
  std::vector<int64_t> total, prompt;
  for (int64_t i = 0; i < data.examples(); ++i) {
    total.push_back(data.length(i));
    prompt.push_back(data.prompt_len[i]);
  }
  Json j = Json::object();
  j["sequences"] = s.sequences;
  j["sequences_without_caption"] = s.sequences_without_caption;
  j["examples"] = s.kept();
  j["examples_by_task"] = by_task(s.examples);
  j["dropped_too_long"] = s.dropped();
  j["dropped_too_long_by_task"] = by_task(s.dropped_too_long);
  j["prompt_boundary_merges"] = s.boundary_merges;
  j["tokens"] = distribution(total);
  j["prompt_tokens"] = distribution(prompt);
  j["token_histogram"] = histogram(total);
  j["answer_codes"] = s.answer_codes;
  j["answer_tokens"] = s.answer_tokens;
  j["tokens_per_code"] = s.answer_codes ? double(s.answer_tokens) / double(s.answer_codes) : 0.0;
  return j;
}

}  // namespace

int64_t SplitStats::kept() const {
  int64_t n = 0;
  for (int64_t x : examples) n += x;
  return n;
}

int64_t SplitStats::dropped() const {
  int64_t n = 0;
  for (int64_t x : dropped_too_long) n += x;
  return n;
}

void SplitStats::add(const SplitStats& o) {
  sequences += o.sequences;
  sequences_without_caption += o.sequences_without_caption;
  for (int t = 0; t < kTaskCount; ++t) {
    examples[t] += o.examples[t];
    dropped_too_long[t] += o.dropped_too_long[t];
  }
  boundary_merges += o.boundary_merges;
  answer_tokens += o.answer_tokens;
  answer_codes += o.answer_codes;
}

Json stats_json(const InstructStats& stats, const InstructionsFile& file) {
  Json j = Json::object();
  j["format"] = "motiongpt.instructions.stats";
  j["version"] = 1;
  j["max_seq_len"] = file.max_seq_len;
  j["seed"] = file.seed;
  j["tokenizer_sha256"] = file.tokenizer_sha256;
  j["short_span_captions"] = stats.short_span_captions;
  j["empty_captions"] = stats.empty_captions;
  Json splits = Json::object();
  for (const auto& [name, s] : stats.splits) splits[name] = split_json(s, file.splits.at(name));
  j["splits"] = splits;
  int64_t kept = 0;
  for (const auto& [name, s] : stats.splits) kept += s.kept();
  j["build_seconds"] = stats.elapsed_s;
  j["examples_per_second"] = stats.elapsed_s > 0 ? double(kept) / stats.elapsed_s : 0.0;
  return j;
}

void log_stats(const InstructStats& stats, const InstructionsFile& file) {
  for (const auto& [name, s] : stats.splits) {
    const InstructionSplit& d = file.splits.at(name);
    int64_t tokens = d.offsets.empty() ? 0 : d.offsets.back();
    spdlog::info("instruct: {}: {} examples from {} sequences, {} tokens (mean {:.1f}), {:.2f} tokens/code",
                 name, s.kept(), s.sequences, tokens, s.kept() ? double(tokens) / double(s.kept()) : 0.0,
                 s.answer_codes ? double(s.answer_tokens) / double(s.answer_codes) : 0.0);
    for (int t = 0; t < kTaskCount; ++t)
      if (s.examples[t] || s.dropped_too_long[t])
        spdlog::info("instruct: {}: {:<16} {} examples, {} dropped (> {} tokens)", name,
                     task_name(TaskKind(t)), s.examples[t], s.dropped_too_long[t], file.max_seq_len);
    if (s.sequences_without_caption)
      spdlog::warn("instruct: {}: {} sequences have no usable caption", name, s.sequences_without_caption);
    if (s.boundary_merges)
      spdlog::warn("instruct: {}: {} examples merge a token across the prompt/answer boundary "
                   "(prompt_len moved back to the common prefix)", name, s.boundary_merges);
  }
  if (stats.short_span_captions)
    spdlog::info("instruct: {} span captions skipped (shorter than instruct.min_span_codes)",
                 stats.short_span_captions);
  if (stats.empty_captions) spdlog::warn("instruct: {} empty captions skipped", stats.empty_captions);
}

std::string stats_path_for(const std::string& output_path) {
  std::filesystem::path p(output_path);
  return (p.parent_path() / (p.stem().string() + ".stats.json")).string();
}

}  // namespace mg
