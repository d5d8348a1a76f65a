// instructions.h5 schema (layout in instructions_file.h): validated write, checked read.
#include "dataprep/h5/instructions_file.h"

#include <optional>

#include "core/build_info.h"
#include "core/error.h"
#include "dataprep/h5/h5io.h"

namespace mg {
namespace {

constexpr const char* kInstructionsFormat = "motiongpt.instructions";
constexpr int64_t kInstructionsVersion = 1;
const char* const kTaskNames[kTaskCount] = {"t2m",  "init",    "last",           "key",
                                            "inbetween", "m2t", "predict", "predict_notext",
                                            "inbetween_notext"};

// A broken invariant of a split: the dataset it is in, the row, and what is wrong.
struct Problem {
  std::string field, message;
  int64_t row = -1;
};

// Checks one split against the file's header. Shared by the writer (a problem is our
// bug) and the reader (a problem is a damaged or foreign file).
std::optional<Problem> find_problem(const InstructionSplit& s, const InstructionsFile& f) {
  const int64_t n = s.examples();
  if (int64_t(s.offsets.size()) != n + 1) return Problem{"offsets", "must have prompt_len+1 rows"};
  if (s.task.size() != size_t(n) || s.motion.size() != size_t(n) || s.caption.size() != size_t(n))
    return Problem{"task", "task, motion and caption must have one row per example"};
  if (s.offsets[0] != 0) return Problem{"offsets", "must start at 0", 0};
  if (s.offsets[n] != int64_t(s.tokens.size()))
    return Problem{"offsets", "last offset must equal the token count", n};
  for (int64_t i = 0; i < n; ++i) {
    const int64_t len = s.length(i);
    if (len < 3) return Problem{"offsets", "an example needs BOS, tokens and EOS", i + 1};
    if (s.prompt_len[i] < 1 || s.prompt_len[i] >= len - 1)
      return Problem{"prompt_len", "must be in [1, length-2] (BOS + prompt, then answer, EOS)", i};
    if (s.task[i] >= kTaskCount) return Problem{"task", "unknown task " + std::to_string(s.task[i]), i};
    if (s.motion[i] < 0 || s.caption[i] < 0) return Problem{"motion", "negative index", i};
    if (s.tokens[s.offsets[i]] != f.bos_id || s.tokens[s.offsets[i + 1] - 1] != f.eos_id)
      return Problem{"tokens", "example must start with BOS and end with EOS", i};
  }
  for (size_t k = 0; k < s.tokens.size(); ++k)
    if (s.tokens[k] < 0 || s.tokens[k] >= f.vocab_size)
      return Problem{"tokens", "token " + std::to_string(s.tokens[k]) + " outside the vocabulary", int64_t(k)};
  return std::nullopt;
}

void write_body(H5File& h, const InstructionsFile& f) {
  h.set_attr("/", "format", kInstructionsFormat);
  h.set_attr("/", "version", kInstructionsVersion);
  h.set_attr("/", "tokenizer_sha256", f.tokenizer_sha256);
  h.set_attr("/", "codes_sha256", f.codes_sha256);
  h.set_attr("/", "motions_sha256", f.motions_sha256);
  h.set_attr("/", "template_version", int64_t(f.template_version));
  h.set_attr("/", "seed", f.seed);
  h.set_attr("/", "max_seq_len", int64_t(f.max_seq_len));
  h.set_attr("/", "bos_id", int64_t(f.bos_id));
  h.set_attr("/", "eos_id", int64_t(f.eos_id));
  h.set_attr("/", "vocab_size", int64_t(f.vocab_size));
  h.set_attr("/", "config", f.config_yaml);
  h.set_attr("/", "motiongpt_version", build_version());
  for (const auto& [name, s] : f.splits) {
    const std::string g = "/" + name + "/";
    h.write(g + "tokens", s.tokens);
    h.write(g + "offsets", s.offsets);
    h.write(g + "prompt_len", s.prompt_len);
    h.write(g + "task", s.task);
    h.write(g + "motion", s.motion);
    h.write(g + "caption", s.caption);
  }
}

void read_header(const H5File& h, InstructionsFile& f) {
  const std::string format = h.attr_string("/", "format");
  if (format != kInstructionsFormat)
    throw h.error("@format", "expected \"" + std::string(kInstructionsFormat) + "\", got \"" + format + "\"")
        .hint("this is not an instructions.h5 file");
  const int64_t version = h.attr_int("/", "version");
  if (version != kInstructionsVersion)
    throw h.error("@version", "expected " + std::to_string(kInstructionsVersion) + ", got " + std::to_string(version))
        .hint("re-run `motiongpt instruct` with this build");
  f.tokenizer_sha256 = h.attr_string("/", "tokenizer_sha256");
  f.codes_sha256 = h.attr_string("/", "codes_sha256");
  f.motions_sha256 = h.attr_string("/", "motions_sha256");
  f.template_version = int(h.attr_int("/", "template_version"));
  f.seed = h.attr_int("/", "seed");
  f.max_seq_len = int(h.attr_int("/", "max_seq_len"));
  f.bos_id = int(h.attr_int("/", "bos_id"));
  f.eos_id = int(h.attr_int("/", "eos_id"));
  f.vocab_size = int(h.attr_int("/", "vocab_size"));
  f.config_yaml = h.attr_string("/", "config");
  if (f.vocab_size <= 0) throw h.error("@vocab_size", "must be positive");
}

InstructionSplit read_split(const H5File& h, const std::string& name) {
  const std::string g = "/" + name + "/";
  InstructionSplit s;
  s.prompt_len = h.read_1d<int32_t>(g + "prompt_len");
  const int64_t n = s.examples();
  s.offsets = h.read_1d<int64_t>(g + "offsets", n + 1, "prompt_len+1");
  s.task = h.read_1d<uint8_t>(g + "task", n, "prompt_len");
  s.motion = h.read_1d<int32_t>(g + "motion", n, "prompt_len");
  s.caption = h.read_1d<int32_t>(g + "caption", n, "prompt_len");
  s.tokens = h.read_1d<int32_t>(g + "tokens");
  return s;
}

}  // namespace

const char* task_name(TaskKind t) {
  const int i = int(t);
  if (i < 0 || i >= kTaskCount) throw internal_error("task_name: unknown task " + std::to_string(i));
  return kTaskNames[i];
}

TaskKind parse_task(const std::string& name) {
  for (int i = 0; i < kTaskCount; ++i)
    if (name == kTaskNames[i]) return TaskKind(i);
  throw bad_input("unknown task '" + name + "'")
      .hint("tasks are t2m, init, last, key, inbetween, m2t, predict, predict_notext, inbetween_notext");
}

bool task_has_caption(TaskKind t) {
  return t != TaskKind::M2T && t != TaskKind::PredictNoText && t != TaskKind::InbetweenNoText;
}

TaskKind condition_shape(TaskKind t) {
  switch (t) {
    case TaskKind::Predict:
    case TaskKind::PredictNoText: return TaskKind::Init;
    case TaskKind::InbetweenNoText: return TaskKind::Inbetween;
    default: return t;
  }
}

void write_instructions(const std::string& path, const InstructionsFile& f) {
  for (const auto& [name, s] : f.splits)
    if (auto p = find_problem(s, f))
      throw internal_error("write_instructions: /" + name + "/" + p->field + ": " + p->message +
                           (p->row >= 0 ? " (row " + std::to_string(p->row) + ")" : ""));
  write_h5_atomically(path, [&](H5File& h) { write_body(h, f); });
}

InstructionsFile read_instructions_header(const std::string& path) {
  H5File h = H5File::open(path);
  InstructionsFile f;
  read_header(h, f);
  return f;
}

InstructionsFile read_instructions(const std::string& path) {
  H5File h = H5File::open(path);
  InstructionsFile f;
  read_header(h, f);
  for (const std::string& name : h.list("/")) {
    InstructionSplit s = read_split(h, name);
    if (auto p = find_problem(s, f)) {
      Error e = h.error("/" + name + "/" + p->field, p->message);
      if (p->row >= 0) e.row(p->row);
      throw e;
    }
    f.splits[name] = std::move(s);
  }
  return f;
}

}  // namespace mg
