#include "pipeline/stages/generate_setup.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/generate/answer_parser.h"
#include "trainer/generate/pose_condition.h"

namespace mg {
namespace {

// Prompts of one `motiongpt generate` invocation: --prompts FILE, or --text with
// --task and a condition (--codes, or --motion FILE --frames a,b).
std::vector<PromptSpec> cli_prompts(const GenerateJob& job, const StageArgs& a) {
  if (a.has("prompts")) return read_prompt_file(a.get("prompts"), job.vqvae.nb_code);
  PromptSpec p;
  p.name = a.get("name");
  p.text = a.get("text");
  p.task = parse_task(a.get("task"));
  if (a.has("codes")) p.condition = parse_code_list(a.get("codes"), job.vqvae.nb_code, "--codes");
  if (a.has("motion")) {
    MotionEncoderSetup enc{job.vqvae_weights, job.vqvae, job.mean, job.std, job.skeleton, job.device};
    std::vector<int64_t> frames;
    for (int64_t f : parse_code_list(a.get("frames"), INT64_MAX, "--frames")) frames.push_back(f);
    p.condition = codes_at_frames(encode_motion_file(a.get("motion"), enc), frames,
                                  job.vqvae.downsample(), a.get("motion"));
  }
  return {p};
}

}  // namespace

Stage make_generate_stage() {
  Stage s;
  s.name = "generate";
  s.summary = "text (+ pose tokens) -> motion codes -> features, joints, BVH, GIF";
  s.usage =
      "In `pipeline run`: one sample per generate.tasks entry from the first test motions.\n"
      "Alone: --text \"a person waves\" [--task init --codes 12,40 | --motion clip.npy\n"
      "--frames 0,1] or --prompts prompts.jsonl (one JSON object per line: text, task,\n"
      "codes, name). Samples go to <work_dir>/<generate.output>/<name>/.";
  s.in_pipeline = true;
  s.sections = {"model", "generate", "vqvae", "instruct"};
  s.excluded_keys = {"vqvae.dir", "vqvae.train"};  // they act through the weights, an input
  s.flags = {{"text", "motion description", true, ""},
             {"task", "t2m | init | last | key | inbetween", true, "t2m"},
             {"codes", "condition codes, e.g. 12,40,301", true, ""},
             {"motion", "condition motion: .npy features/joints or .bvh", true, ""},
             {"frames", "frames of --motion to condition on, e.g. 0 or 0,60,120", true, "0"},
             {"prompts", "JSON-lines prompt file", true, ""},
             {"name", "sample folder name", true, "sample"}};
  s.inputs = generate_inputs;
  s.outputs = [](const Config& c) { return std::vector<std::string>{c.in_work_dir(c.generate.output) + "/index.json"}; };
  s.run = [](const Config& c, const StageArgs& a) {
    GenerateJob job = make_generate_job(c);
    if (a.has("text") || a.has("prompts")) {
      for (const auto& r : run_generate(job, cli_prompts(job, a)))
        spdlog::info("{}: {} codes{} -> {}", r.prompt.name, r.codes.size(),
                     r.strict_ok ? "" : " (answer did not parse: " + r.error + ")", r.dir);
      return 0;
    }
    write_generate_index(c, run_generate(job, split_prompts(c, job)));  // pipeline mode
    return 0;
  };
  return s;
}

}  // namespace mg
