#include "pipeline/stages/generate_setup.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/instruct/conditions.h"
#include "core/random.h"

namespace mg {

GenerateJob make_generate_job(const Config& c) {
  GenerateJob job;
  job.model = c.model;
  job.model.dir = c.in_work_dir(c.model.dir);
  if (!c.model.tokenizer.empty()) job.model.tokenizer = c.in_work_dir(c.model.tokenizer);
  const auto inputs = generate_inputs(c);
  job.adapter = inputs[1];
  job.vqvae_weights = inputs[2];
  job.vqvae = c.vqvae.model;
  const MotionsFile m = read_motions(c.in_work_dir(c.data.output));
  job.mean = m.mean;
  job.std = m.std;
  job.skeleton = m.joints == 21 ? "kit" : "humanml3d";
  job.fps = m.fps;
  job.opts = c.generate;
  job.seed = uint64_t(c.generate.seed > 0 ? c.generate.seed : c.run.seed);
  job.device = c.run.device;
  job.output_dir = c.in_work_dir(c.generate.output);
  return job;
}

std::vector<std::string> generate_inputs(const Config& c) {
  const std::string adapter = c.generate.adapter.empty() ? c.in_work_dir(c.finetune.output + "/adapter")
                                                         : c.in_work_dir(c.generate.adapter);
  return {c.in_work_dir(c.model.dir), adapter,
          c.in_work_dir(c.generate.vqvae.empty() ? c.vqvae.weights : c.generate.vqvae),
          c.in_work_dir(c.data.output), c.in_work_dir(c.tokenize.output)};
}

std::vector<PromptSpec> split_prompts(const Config& c, const GenerateJob& job) {
  const MotionsFile m = read_motions(c.in_work_dir(c.data.output));
  const std::string codes_path = c.in_work_dir(c.tokenize.output);
  const CodesFile codes = read_codes(codes_path);
  auto split = codes.splits.find(c.generate.split);
  if (split == codes.splits.end() || split->second.empty())
    throw bad_input("split '" + c.generate.split + "' is missing or empty").file(codes_path);
  std::vector<int64_t> caption_of(m.ids.size(), -1);
  for (size_t k = 0; k < m.caption_motion.size(); ++k)
    if (caption_of[size_t(m.caption_motion[k])] < 0) caption_of[size_t(m.caption_motion[k])] = int64_t(k);
  std::vector<PromptSpec> prompts;
  for (const auto& name : c.generate.tasks) {
    const TaskKind task = parse_task(name);
    int64_t made = 0;
    for (int32_t s : split->second) {
      if (made == c.generate.samples_per_task) break;
      const int64_t cap = caption_of[size_t(codes.motion[size_t(s)])];
      if (cap < 0 || codes.length(s) == 0) continue;
      PromptSpec p;
      p.name = name + "_" + codes.ids[size_t(s)];
      p.text = m.caption_text[size_t(cap)];
      p.task = task;
      const int16_t* seq = codes.codes.data() + codes.offsets[size_t(s)];
      SplitMix64 rng(job.seed, {uint64_t(s), uint64_t(task), 99});
      for (int16_t v : choose_condition(task, seq, size_t(codes.length(s)), c.instruct, rng)) p.condition.push_back(v);
      if (task != TaskKind::T2M && p.condition.empty()) continue;
      p.seed_key = uint64_t(prompts.size());
      prompts.push_back(std::move(p));
      ++made;
    }
  }
  if (prompts.empty()) throw bad_input("no prompts could be made from split " + c.generate.split).file(codes_path);
  return prompts;
}

void write_generate_index(const Config& c, const std::vector<SampleResult>& results) {
  Json arr = Json::array();
  for (const auto& r : results) {
    Json j = Json::object();
    j["name"] = r.prompt.name;
    j["task"] = task_name(r.prompt.task);
    j["text"] = r.prompt.text;
    j["parsed"] = r.strict_ok;
    j["codes"] = int64_t(r.codes.size());
    j["dir"] = r.dir;
    arr.push_back(j);
  }
  write_file_atomically(c.in_work_dir(c.generate.output) + "/index.json", arr.dump(2) + "\n");
}

}  // namespace mg
