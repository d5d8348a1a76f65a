#include "dataprep/instruct/instruct_inputs.h"

#include <algorithm>
#include <set>

#include "core/error.h"
#include "core/file_digest_cache.h"
#include "dataprep/instruct/instruction_builder.h"
#include "dataprep/instruct/prompt_template.h"

namespace mg {
namespace {

void check_hash_link(const InstructInputs& in, const InstructPaths& paths) {
  if (in.codes.motions_sha256 == in.motions_sha256) return;
  throw bad_input("codes were made from a different motions.h5 (codes expect sha256 " +
                  in.codes.motions_sha256 + ", " + paths.motions + " has " + in.motions_sha256 + ")")
      .file(paths.codes)
      .field("@motions_sha256")
      .hint("re-run `motiongpt tokenize` on this motions.h5, or point instruct.motions at "
            "the file the codes came from");
}

void check_splits(const InstructInputs& in, const InstructOptions& o, const InstructPaths& paths) {
  if (o.splits.empty()) throw bad_input("no splits listed").field("instruct.splits");
  std::set<std::string> seen;
  for (const std::string& s : o.splits) {
    if (!seen.insert(s).second) throw bad_input("split '" + s + "' is listed twice").field("instruct.splits");
    auto it = in.codes.splits.find(s);
    if (it == in.codes.splits.end() || it->second.empty())
      throw bad_input("split '" + s + "' has no code sequences")
          .file(paths.codes)
          .field("/splits/" + s)
          .hint(s == "test" ? "the reference never tokenizes test; drop it from instruct.splits "
                              "or tokenize the test split"
                            : "re-run `motiongpt tokenize`, or drop the split from instruct.splits");
  }
}

}  // namespace

InstructInputs load_instruct_inputs(const InstructOptions& o, const InstructPaths& paths) {
  parse_task_list(o.tasks);  // fail on a bad task list before reading anything big
  InstructInputs in;
  in.codes = read_codes(paths.codes);
  in.codes_sha256 = cached_sha256_file(paths.codes);
  in.motions_sha256 = cached_sha256_file(paths.motions);
  check_hash_link(in, paths);
  in.captions = read_motion_captions(paths.motions);
  check_splits(in, o, paths);
  in.pairing = pair_captions(in.captions, in.codes, o, paths.codes);
  return in;
}

std::vector<std::string> tokenizer_corpus(const InstructInputs& in, const InstructOptions& o) {
  std::vector<std::string> s;
  auto train = in.codes.splits.find("train");
  if (train == in.codes.splits.end()) return s;
  for (int32_t seq : train->second) {
    for (const CaptionSlice& c : in.pairing.per_sequence[size_t(seq)])
      s.push_back(in.captions.text[size_t(c.caption)]);
    const int16_t* codes = in.codes.codes.data() + in.codes.offsets[seq];
    s.push_back(format_codes(codes, size_t(in.codes.length(seq))));
  }
  // Template lines as often as they occur in the data (once per sequence and task), so
  // BPE merges them into few tokens (capped: past a few thousand, more repeats change
  // nothing but the training time).
  std::vector<std::string> lines;
  for (TaskKind t : parse_task_list(o.tasks)) {
    const std::string prompt = render_prompt(task_instruction(t), task_input(t, "a", {1, 2}));
    size_t begin = 0;
    for (size_t nl; (nl = prompt.find('\n', begin)) != std::string::npos; begin = nl + 1)
      if (nl > begin) lines.push_back(prompt.substr(begin, nl - begin));
    lines.push_back(prompt.substr(begin));
  }
  const size_t repeats = std::min<size_t>(train->second.size(), 2000);
  for (size_t r = 0; r < repeats; ++r) s.insert(s.end(), lines.begin(), lines.end());
  return s;
}

}  // namespace mg
