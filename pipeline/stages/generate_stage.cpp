#include <filesystem>

#include "core/error.h"
#include "core/log.h"
#include "pipeline/stages/generate_setup.h"
#include "pipeline/stages/mpi_launch.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/distributed/communicator.h"
#include "trainer/generate/answer_parser.h"
#include "trainer/generate/generate_report.h"
#include "trainer/generate/pose_condition.h"
#include "trainer/generate/sample_writer.h"
#include "trainer/generate/sharded_generate.h"
#include "trainer/generate/split_prompts.h"
#include "trainer/runtime/compute_threads.h"

namespace mg {
namespace {

// The three ways to say what to generate; exactly one is given.
constexpr const char* kModes[] = {"text", "prompts", "from-split"};

// The mode the flags ask for, after checking that every given flag applies to it and has
// a valid value: a flag that would be ignored is an error naming it.
std::string checked_mode(const StageArgs& a) {
  std::vector<std::string> modes;
  for (const char* m : kModes)
    if (a.has(m)) modes.push_back(m);
  if (modes.empty())
    throw bad_input("nothing to generate").field("generate")
        .hint("give --text \"...\", --prompts FILE, or --from-split (what `pipeline run` makes)");
  if (modes.size() > 1)
    throw bad_input("--" + modes[0] + " and --" + modes[1] + " exclude each other").field("--" + modes[1]);
  const std::string mode = modes[0];
  for (const char* f : {"task", "codes", "motion", "frames", "name"})
    if (a.has(f) && mode != "text")
      throw bad_input("applies only with --text, not with --" + mode).field(std::string("--") + f);
  if (mode != "text") return mode;
  if (a.get("text").empty()) throw bad_input("is empty").field("--text");
  TaskKind task = TaskKind::T2M;
  try {
    task = parse_task(a.get("task"));
  } catch (const Error&) {
    throw bad_input("unknown task '" + a.get("task") + "'").field("--task")
        .hint("one of t2m, init, last, key, inbetween");
  }
  if (task == TaskKind::T2M) {
    for (const char* f : {"codes", "motion", "frames"})
      if (a.has(f)) throw bad_input("is a pose condition, --task t2m takes none").field(std::string("--") + f)
                        .hint("use --task init, last, key or inbetween");
  } else if (a.has("codes") == a.has("motion")) {
    throw bad_input(a.has("codes") ? "--codes and --motion exclude each other"
                                   : "--task " + a.get("task") + " needs a pose condition")
        .field("--task").hint("give --codes 12,40 or --motion FILE [--frames 0,60]");
  }
  if (a.has("frames") && !a.has("motion")) throw bad_input("applies only with --motion").field("--frames");
  return mode;
}

// Prompts of --prompts FILE, or of --text with --task and a condition (--codes, or
// --motion FILE --frames a,b).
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

// Where a run's page goes: the pipeline's samples are <output>/report.html; a --text
// sample's page is in its own folder and a prompt file's is named after the file, so
// neither replaces the pipeline's.
std::string report_path(const std::string& output_dir, const std::string& mode, const StageArgs& a) {
  if (mode == "from-split") return output_dir + "/report.html";
  if (mode == "text") return output_dir + "/" + a.get("name") + "/report.html";
  return output_dir + "/" + std::filesystem::path(a.get("prompts")).stem().string() + ".report.html";
}

}  // namespace

Stage make_generate_stage() {
  Stage s;
  s.name = "generate";
  s.summary = "text (+ pose tokens) -> motion codes -> features, joints, BVH, GIF";
  s.usage =
      "One of:\n"
      "  --text \"a person waves\" [--task t2m | --task init|last|key|inbetween (--codes 12,40 |\n"
      "      --motion clip.npy [--frames 0,1])] [--name NAME]\n"
      "  --prompts prompts.jsonl   one JSON object per line: text, task, codes, name\n"
      "  --from-split              what `pipeline run` makes: generate.samples_per_task samples\n"
      "      per generate.tasks entry from the first generate.split motions, and index.json\n"
      "A flag that does not apply to the chosen mode is an error. Samples go to\n"
      "<work_dir>/<generate.output>/<name>/ and a page that plays them: report.html there\n"
      "(--from-split), <name>/report.html (--text), <prompts file stem>.report.html (--prompts).\n"
      "Under `mpirun -np N` (or with generate.ranks)\n"
      "the ranks share the prompts; every sample is the one of a single process.";
  s.in_pipeline = true;
  s.sections = {"model", "generate", "vqvae", "instruct"};
  // The weights act through the files (inputs); the ranks and the launcher never change
  // a sample.
  s.excluded_keys = {"vqvae.dir", "vqvae.train", "generate.ranks", "generate.mpirun"};
  s.flags = {{"text", "motion description", true, ""},
             {"task", "t2m | init | last | key | inbetween (with --text)", true, "t2m"},
             {"codes", "condition codes, e.g. 12,40,301", true, ""},
             {"motion", "condition motion: .npy features/joints or .bvh", true, ""},
             {"frames", "frames of --motion to condition on, e.g. 0 or 0,60,120", true, "0"},
             {"prompts", "JSON-lines prompt file", true, ""},
             {"from-split", "samples of the generate.split motions (the pipeline's mode)", false, ""},
             {"name", "sample folder name (with --text)", true, "sample"}};
  s.pipeline_flags = {{"from-split", "true"}};
  s.inputs = generate_inputs;
  s.outputs = [](const Config& c) { return std::vector<std::string>{c.in_work_dir(c.generate.output) + "/index.json"}; };
  s.run = [](const Config& c, const StageArgs& a) {
    const std::string mode = checked_mode(a);
    if (!launched_by_mpi() && c.generate.ranks > 1)
      return launch_under_mpirun(c, "generate", c.generate.ranks, c.generate.mpirun, "generate.mpirun",
                                 c.in_work_dir(c.generate.output), a.as_argv());
    std::unique_ptr<Communicator> comm = make_communicator();
    if (comm->size() > 1) {
      init_logging(comm->rank(), c.run.log_level);
      set_compute_threads(threads_per_process(c.run.threads, comm->local_size()));
    }
    GenerateJob job = make_generate_job(c);
    std::vector<PromptSource> sources;
    const std::vector<PromptSpec> prompts =
        mode == "from-split" ? split_prompts(c.in_work_dir(c.data.output), c.in_work_dir(c.tokenize.output),
                                             c.generate, c.instruct, job.seed, &sources)
                             : cli_prompts(job, a);
    const std::vector<Json> index = generate_sharded(job, prompts, *comm);
    if (comm->is_root()) {
      if (mode == "from-split") write_sample_index(job.output_dir, index);
      const std::string page = report_path(job.output_dir, mode, a);
      write_generate_report(page, index, skeleton_by_name(job.skeleton), job.fps, training_curves_of(c),
                            split_ground_truths(c.in_work_dir(c.data.output), prompts, sources));
      spdlog::info("generate: {} sample(s); open {} to watch them", index.size(), page);
    }
    return 0;
  };
  return s;
}

}  // namespace mg
