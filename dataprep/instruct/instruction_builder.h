#pragma once
// InstructionBuilder: code sequences + paired captions -> the examples of one split.
// File order is deterministic: sequences in the order of codes.h5 /splits/<split>, then
// captions, then tasks in TaskKind order. Which caption (captions: one | one_per_task |
// all) and which key positions are drawn from per-example generators (core/random.h),
// so the result depends on the seed only, not on the number of threads.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/instructions_file.h"
#include "dataprep/instruct/answer_layout.h"
#include "dataprep/instruct/caption_pairing.h"
#include "dataprep/instruct/example_tokens.h"
#include "dataprep/instruct/instruct_options.h"
#include "dataprep/instruct/instruct_stats.h"
#include "dataprep/instruct/motion_captions.h"
#include "dataprep/instruct/prompt_template.h"
#include "dataprep/tokenizer/tokenizer.h"

namespace mg {

// One example to make: which codes, which caption, which task.
struct ExamplePlan {
  int32_t sequence;     // index into codes.h5 /ids
  CaptionSlice slice;   // caption and the codes it covers
  TaskKind task;
};

// A built example with its text, for `instruct --show`.
struct PreviewExample {
  ExamplePlan plan;
  RenderedExample text;
  ExampleTokens tokens;
};

// Validated task list of the options (TaskKind order, no duplicates); mg::Error naming
// instruct.tasks otherwise.
std::vector<TaskKind> parse_task_list(const std::vector<std::string>& names);
// The same for instruct.reversed_tasks, which may be empty.
std::vector<TaskKind> parse_reversed_tasks(const std::vector<std::string>& names);

class InstructionBuilder {
 public:
  // Keeps references: every argument must outlive the builder.
  InstructionBuilder(const CodesFile& codes, const MotionCaptions& captions,
                     const CaptionPairing& pairing, const Tokenizer& tokenizer,
                     const InstructOptions& options, uint64_t seed);

  // The examples of `split` in file order; counts sequences without a caption.
  std::vector<ExamplePlan> plan(const std::string& split, SplitStats& stats) const;
  // Draws the condition and renders the text of one example.
  RenderedExample render(const ExamplePlan& p) const;
  // Plans, renders and tokenizes a split on `threads` workers (>= 1); examples over
  // max_seq_len are dropped and counted in `stats`.
  InstructionSplit build(const std::string& split, int threads, SplitStats& stats) const;
  // The first `count` examples of `split` that fit max_seq_len.
  std::vector<PreviewExample> preview(const std::string& split, int64_t count) const;

 private:
  void build_range(const std::vector<ExamplePlan>& plans, size_t begin, size_t end,
                   InstructionSplit& out, SplitStats& stats) const;

  const CodesFile& codes_;
  const MotionCaptions& captions_;
  const CaptionPairing& pairing_;
  const Tokenizer& tokenizer_;
  const InstructOptions& options_;
  std::vector<TaskKind> tasks_;
  AnswerLayouts layouts_;
  uint64_t seed_;
};

}  // namespace mg
