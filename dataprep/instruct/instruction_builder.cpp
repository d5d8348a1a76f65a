#include "dataprep/instruct/instruction_builder.h"

#include <algorithm>
#include <exception>

#include "core/error.h"
#include "core/parallel_for.h"
#include "core/progress.h"
#include "dataprep/instruct/conditions.h"
#include "core/random.h"

namespace mg {
namespace {

// What a draw is for; part of its key.
enum class Draw : uint64_t { Caption = 1, Condition = 2 };

constexpr size_t kBatch = 4096;  // examples per parallel round (one progress step)

// Appends `part` (offsets starting at 0) to `out` (offsets already holding its start).
void append_split(InstructionSplit& out, const InstructionSplit& part) {
  const int64_t base = out.offsets.back();
  out.tokens.insert(out.tokens.end(), part.tokens.begin(), part.tokens.end());
  for (size_t i = 1; i < part.offsets.size(); ++i) out.offsets.push_back(base + part.offsets[i]);
  out.prompt_len.insert(out.prompt_len.end(), part.prompt_len.begin(), part.prompt_len.end());
  out.task.insert(out.task.end(), part.task.begin(), part.task.end());
  out.motion.insert(out.motion.end(), part.motion.begin(), part.motion.end());
  out.caption.insert(out.caption.end(), part.caption.begin(), part.caption.end());
}

}  // namespace

namespace {

std::vector<TaskKind> parse_tasks(const std::vector<std::string>& names, const std::string& field) {
  std::vector<TaskKind> tasks;
  for (const auto& n : names) {
    TaskKind t = parse_task(n);
    if (std::find(tasks.begin(), tasks.end(), t) != tasks.end())
      throw bad_input("task '" + n + "' is listed twice").field(field);
    tasks.push_back(t);
  }
  std::sort(tasks.begin(), tasks.end());
  return tasks;
}

}  // namespace

std::vector<TaskKind> parse_task_list(const std::vector<std::string>& names) {
  std::vector<TaskKind> tasks = parse_tasks(names, "instruct.tasks");
  if (tasks.empty()) throw bad_input("no tasks listed").field("instruct.tasks");
  return tasks;
}

std::vector<TaskKind> parse_reversed_tasks(const std::vector<std::string>& names) {
  return parse_tasks(names, "instruct.reversed_tasks");
}

InstructionBuilder::InstructionBuilder(const CodesFile& codes, const MotionCaptions& captions,
                                       const CaptionPairing& pairing, const Tokenizer& tokenizer,
                                       const InstructOptions& options, uint64_t seed)
    : codes_(codes), captions_(captions), pairing_(pairing), tokenizer_(tokenizer),
      options_(options), tasks_(parse_task_list(options.tasks)),
      layouts_(options), seed_(seed) {}

std::vector<ExamplePlan> InstructionBuilder::plan(const std::string& split, SplitStats& stats) const {
  auto it = codes_.splits.find(split);
  if (it == codes_.splits.end()) throw internal_error("plan: codes have no split " + split);
  std::vector<ExamplePlan> plans;
  for (int32_t seq : it->second) {
    ++stats.sequences;
    const auto& slices = pairing_.per_sequence[size_t(seq)];
    if (slices.empty()) { ++stats.sequences_without_caption; continue; }
    const uint64_t n = slices.size();
    if (options_.captions == "all") {
      for (const CaptionSlice& s : slices)
        for (TaskKind t : tasks_) plans.push_back({seq, s, t});
    } else if (options_.captions == "one_per_task") {
      for (TaskKind t : tasks_) {
        SplitMix64 rng(seed_, {uint64_t(Draw::Caption), uint64_t(seq), uint64_t(t)});
        plans.push_back({seq, slices[rng.below(n)], t});
      }
    } else {  // one: the reference's single caption shared by every task
      SplitMix64 rng(seed_, {uint64_t(Draw::Caption), uint64_t(seq)});
      const CaptionSlice& s = slices[rng.below(n)];
      for (TaskKind t : tasks_) plans.push_back({seq, s, t});
    }
  }
  return plans;
}

RenderedExample InstructionBuilder::render(const ExamplePlan& p) const {
  const int16_t* c = codes_.codes.data() + codes_.offsets[p.sequence] + p.slice.begin;
  const size_t length = size_t(p.slice.end - p.slice.begin);
  SplitMix64 rng(seed_, {uint64_t(Draw::Condition), uint64_t(p.sequence),
                         uint64_t(p.slice.caption), uint64_t(p.task)});
  const std::vector<size_t> positions = condition_positions(p.task, length, options_, rng);
  std::vector<int16_t> condition;
  for (size_t i : positions) condition.push_back(c[i]);
  return render_example(p.task, captions_.text[size_t(p.slice.caption)], condition, c, length,
                        layouts_.of(p.task), positions);
}

void InstructionBuilder::build_range(const std::vector<ExamplePlan>& plans, size_t begin,
                                     size_t end, InstructionSplit& out, SplitStats& stats) const {
  out.offsets.assign(1, 0);
  for (size_t k = begin; k < end; ++k) {
    const ExamplePlan& p = plans[k];
    const RenderedExample text = render(p);
    const ExampleTokens t = tokenize_example(tokenizer_, text.prompt, text.answer);
    if (int64_t(t.tokens.size()) > options_.max_seq_len) {
      ++stats.dropped_too_long[int(p.task)];
      continue;
    }
    ++stats.examples[int(p.task)];
    stats.boundary_merges += t.boundary_merged;
    if (!task_answers_text(p.task)) {
      stats.answer_tokens += int64_t(t.tokens.size()) - t.prompt_len - 1;
      stats.answer_codes += p.slice.end - p.slice.begin;
    }
    out.tokens.insert(out.tokens.end(), t.tokens.begin(), t.tokens.end());
    out.offsets.push_back(int64_t(out.tokens.size()));
    out.prompt_len.push_back(t.prompt_len);
    out.task.push_back(uint8_t(p.task));
    out.motion.push_back(p.sequence);
    out.caption.push_back(p.slice.caption);
  }
}

InstructionSplit InstructionBuilder::build(const std::string& split, int threads,
                                           SplitStats& stats) const {
  const std::vector<ExamplePlan> plans = plan(split, stats);
  InstructionSplit out;
  out.offsets.assign(1, 0);
  Progress progress("instruct " + split, int64_t(plans.size()), "examples");
  for (size_t b0 = 0; b0 < plans.size(); b0 += kBatch) {
    const size_t b1 = std::min(plans.size(), b0 + kBatch);
    const size_t workers = size_t(std::max(1, threads));
    std::vector<InstructionSplit> parts(workers);
    std::vector<SplitStats> part_stats(workers);
    parallel_for(int64_t(workers), int(workers), [&](int64_t w) {
      const size_t lo = b0 + (b1 - b0) * size_t(w) / workers, hi = b0 + (b1 - b0) * size_t(w + 1) / workers;
      build_range(plans, lo, hi, parts[size_t(w)], part_stats[size_t(w)]);
    });
    for (size_t w = 0; w < workers; ++w) {
      append_split(out, parts[w]);
      stats.add(part_stats[w]);
    }
    progress.advance(int64_t(b1 - b0));
  }
  progress.finish();
  return out;
}

std::vector<PreviewExample> InstructionBuilder::preview(const std::string& split, int64_t count) const {
  SplitStats unused;
  std::vector<PreviewExample> out;
  for (const ExamplePlan& p : plan(split, unused)) {
    if (int64_t(out.size()) >= count) break;
    RenderedExample text = render(p);
    ExampleTokens t = tokenize_example(tokenizer_, text.prompt, text.answer);
    if (int64_t(t.tokens.size()) > options_.max_seq_len) continue;
    out.push_back({p, std::move(text), std::move(t)});
  }
  return out;
}

}  // namespace mg
