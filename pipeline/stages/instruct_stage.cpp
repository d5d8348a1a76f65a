#include <algorithm>
#include <iostream>
#include <thread>

#include "core/error.h"
#include "dataprep/instruct/instruct.h"
#include "dataprep/instruct/instruct_stats.h"
#include "pipeline/stages/stage_list.h"

namespace mg {
namespace {

InstructPaths instruct_paths(const Config& c) {
  const InstructOptions& o = c.instruct;
  return {c.in_work_dir(o.codes), c.in_work_dir(o.motions.empty() ? c.data.output : o.motions),
          c.in_work_dir(o.tokenizer), c.in_work_dir(o.output)};
}

uint64_t instruct_seed(const Config& c) {
  return uint64_t(c.instruct.seed >= 0 ? c.instruct.seed : int64_t(c.run.seed));
}

int worker_threads(const Config& c) {
  if (c.run.threads > 0) return c.run.threads;
  return int(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

Stage make_instruct_stage() {
  Stage s;
  s.name = "instruct";
  s.summary = "codes.h5 + captions -> tokenized instruction data (instructions.h5)";
  s.usage =
      "Builds the MotionGPT instruction examples (tasks t2m, init, last, key; inbetween when\n"
      "listed in instruct.tasks) from instruct.codes and the captions of motions.h5, tokenizes\n"
      "them with instruct.tokenizer (or a demo BPE model when instruct.train_tokenizer) and\n"
      "writes instruct.output plus <stem>.stats.json. --show N prints N examples as text and\n"
      "writes nothing.";
  s.in_pipeline = true;
  s.sections = {"instruct"};
  s.flags = {{"show", "print this many rendered examples of the first split; write nothing", true, ""}};
  s.inputs = [](const Config& c) {
    InstructPaths p = instruct_paths(c);
    std::vector<std::string> in = {p.codes, p.motions};
    if (!c.instruct.train_tokenizer) in.push_back(p.tokenizer);
    return in;
  };
  s.outputs = [](const Config& c) {
    InstructPaths p = instruct_paths(c);
    std::vector<std::string> out = {p.output, stats_path_for(p.output)};
    if (c.instruct.train_tokenizer) out.push_back(p.tokenizer);
    return out;
  };
  s.run = [](const Config& c, const StageArgs& args) {
    if (args.has("show")) {
      const int64_t n = args.get_int("show");
      if (n < 1) throw bad_input("must be at least 1").field("--show");
      std::cout << preview_instruct(c.instruct, instruct_paths(c), instruct_seed(c), n);
      return 0;
    }
    run_instruct(c.instruct, instruct_paths(c), instruct_seed(c), worker_threads(c), dump_config(c));
    return 0;
  };
  return s;
}

}  // namespace mg
