#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/atomic_file.h"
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

namespace mg {
namespace {

// The three ways to say what to generate; exactly one is given. "text" is one prompt
// from flags: --text, or --task alone for the tasks without a caption (m2t, *_notext).
constexpr const char* kModes[] = {"text", "prompts", "from-split"};

const char* const kTaskHint = "one of t2m, init, last, key, inbetween, predict, m2t, predict_notext, inbetween_notext";

bool is_clip_folder(const StageArgs& a) { return a.has("motion") && std::filesystem::is_directory(a.get("motion")); }

// The mode the flags ask for, after checking that every given flag applies to it and has
// a valid value: a flag that would be ignored is an error naming it.
std::string checked_mode(const StageArgs& a) {
  std::vector<std::string> modes;
  for (const char* m : kModes)
    if (a.has(m) || (std::string(m) == "text" && a.has("task"))) modes.push_back(m);
  auto flag = [&a](const std::string& mode) { return mode == "text" && !a.has("text") ? "task" : mode; };
  if (modes.empty())
    throw bad_input("nothing to generate").field("generate")
        .hint("give --text \"...\", --task m2t --motion FILE|FOLDER, --prompts FILE, or --from-split (what "
              "`pipeline run` makes)");
  if (modes.size() > 1)
    throw bad_input("--" + flag(modes[0]) + " and --" + modes[1] + " exclude each other").field("--" + modes[1]);
  const std::string mode = modes[0];
  for (const char* f : {"codes", "motion", "frames", "name"})
    if (a.has(f) && mode != "text")
      throw bad_input("applies only with --text or --task, not with --" + mode).field(std::string("--") + f);
  if (mode != "text") return mode;
  TaskKind task = TaskKind::T2M;
  try {
    task = parse_task(a.get("task"));
  } catch (const Error&) {
    throw bad_input("unknown task '" + a.get("task") + "'").field("--task").hint(kTaskHint);
  }
  if (task_has_caption(task) && a.get("text").empty())
    throw bad_input(a.has("text") ? "is empty" : "--task " + a.get("task") + " needs a motion description")
        .field("--text");
  if (!task_has_caption(task) && a.has("text"))
    throw bad_input("--task " + a.get("task") + " takes no motion description").field("--text");
  if (task == TaskKind::T2M) {
    for (const char* f : {"codes", "motion", "frames"})
      if (a.has(f)) throw bad_input("is a pose condition, --task t2m takes none").field(std::string("--") + f)
                        .hint("use --task init, last, key, inbetween or predict");
  } else if (a.has("codes") == a.has("motion")) {
    const bool caption = task_answers_text(task);
    throw bad_input(a.has("codes") ? "--codes and --motion exclude each other"
                                   : "--task " + a.get("task") + (caption ? " needs the motion to caption"
                                                                          : " needs a pose condition"))
        .field("--task")
        .hint(caption ? "give --motion clip.bvh|clip.npy|FOLDER or --codes 12,40,..."
                      : "give --codes 12,40 or --motion FILE [--frames 0,60]");
  }
  if (a.has("frames") && !a.has("motion")) throw bad_input("applies only with --motion").field("--frames");
  if (a.has("frames") && task_answers_text(task))
    throw bad_input("--task m2t captions the whole clip").field("--frames");
  if (is_clip_folder(a) && !task_answers_text(task))
    throw bad_input("is a folder; only --task m2t takes a folder of clips").field("--motion");
  if (is_clip_folder(a) && a.has("name"))
    throw bad_input("the samples of a folder are named after its clips").field("--name");
  return mode;
}

// The clips of a folder to caption: its .bvh and .npy files, by name.
std::vector<std::filesystem::path> clips_in(const std::string& folder) {
  std::vector<std::filesystem::path> clips;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".bvh" || ext == ".npy")) clips.push_back(e.path());
  }
  std::sort(clips.begin(), clips.end());
  if (clips.empty()) throw bad_input("holds no .bvh or .npy clip").file(folder).field("--motion");
  return clips;
}

// Prompts of --prompts FILE, or of --text / --task with a condition (--codes, or
// --motion FILE --frames a,b); m2t captions --codes, a --motion clip, or every clip of a
// --motion folder (one sample per clip, named after it).
std::vector<PromptSpec> cli_prompts(const GenerateJob& job, const StageArgs& a) {
  if (a.has("prompts")) return read_prompt_file(a.get("prompts"), job.vqvae.nb_code);
  PromptSpec p;
  p.name = a.get("name");
  p.text = a.get("text");
  p.task = parse_task(a.get("task"));
  if (a.has("codes")) p.condition = parse_code_list(a.get("codes"), job.vqvae.nb_code, "--codes");
  if (!a.has("motion")) return {p};
  const MotionEncoderSetup enc{job.vqvae_weights, job.vqvae, job.mean, job.std, job.skeleton, job.device};
  if (task_answers_text(p.task)) {
    if (!is_clip_folder(a)) {
      p.condition = encode_motion_file(a.get("motion"), enc);
      return {p};
    }
    std::vector<PromptSpec> prompts;
    std::set<std::string> names;
    for (const auto& clip : clips_in(a.get("motion"))) {
      PromptSpec c = p;
      c.name = clip.stem().string();
      if (!names.insert(c.name).second)
        throw bad_input("two clips are named '" + c.name + "' (.bvh and .npy)").file(clip.string()).field("--motion");
      c.condition = encode_motion_file(clip.string(), enc);
      c.seed_key = uint64_t(prompts.size());
      prompts.push_back(std::move(c));
    }
    return prompts;
  }
  std::vector<int64_t> frames;
  for (int64_t f : parse_code_list(a.get("frames"), INT64_MAX, "--frames")) frames.push_back(f);
  p.condition = codes_at_frames(encode_motion_file(a.get("motion"), enc), frames, job.vqvae.downsample(),
                                a.get("motion"));
  return {p};
}

// A folder's name, also when given with a trailing '/'.
std::string folder_stem(const std::string& folder) {
  std::filesystem::path p = std::filesystem::path(folder).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

// Prints every caption (m2t) as "<name>\t<caption>", and for a folder of clips writes
// them to <output>/<folder name>.captions.jsonl: one {"clip", "name", "caption",
// "parsed", "dir"} per line, in file order.
void report_captions(const std::vector<Json>& index, const StageArgs& a, const std::string& output_dir) {
  const bool folder = is_clip_folder(a);
  const std::vector<std::filesystem::path> clips = folder ? clips_in(a.get("motion")) : std::vector<std::filesystem::path>();
  std::string lines;
  for (size_t i = 0; i < index.size(); ++i) {
    const Json& e = index[i];
    if (!e.contains("caption")) continue;
    const std::string name = e.at("name").as_string("name"), caption = e.at("caption").as_string("caption");
    std::printf("%s\t%s\n", name.c_str(), caption.c_str());
    if (!folder) continue;
    Json j = Json::object();
    j["clip"] = clips.at(i).string();
    j["name"] = name;
    j["caption"] = caption;
    j["parsed"] = e.at("parsed").as_bool("parsed");
    j["dir"] = e.at("dir").as_string("dir");
    lines += j.dump() + "\n";
  }
  std::fflush(stdout);
  if (!lines.empty()) {
    const std::string path = output_dir + "/" + folder_stem(a.get("motion")) + ".captions.jsonl";
    write_file_atomically(path, lines);
    spdlog::info("generate: the captions are in {}", path);
  }
}

// Where a run's page goes: the pipeline's samples are <output>/report.html; a --text
// sample's page is in its own folder and a prompt file's is named after the file, so
// neither replaces the pipeline's.
std::string report_path(const std::string& output_dir, const std::string& mode, const StageArgs& a) {
  if (mode == "from-split") return output_dir + "/report.html";
  if (mode == "text" && is_clip_folder(a)) return output_dir + "/" + folder_stem(a.get("motion")) + ".report.html";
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
      "  --text \"a person waves\" [--task t2m | --task init|last|key|inbetween|predict (--codes 12,40 |\n"
      "      --motion clip.npy [--frames 0,1])] [--name NAME]\n"
      "  --task m2t (--motion clip.bvh|clip.npy|FOLDER | --codes 12,40,...) [--name NAME]   captions a\n"
      "      motion; a folder's clips each, into <output>/<folder>.captions.jsonl\n"
      "  --task predict_notext|inbetween_notext (--codes ... | --motion FILE [--frames 0,60])\n"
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
             {"task", "t2m | init | last | key | inbetween | predict (with --text) | m2t | predict_notext | "
                      "inbetween_notext", true, "t2m"},
             {"codes", "condition codes, e.g. 12,40,301", true, ""},
             {"motion", "condition motion (m2t: the motion to caption, or a folder of them): .npy features/joints "
                        "or .bvh", true, ""},
             {"frames", "frames of --motion to condition on, e.g. 0 or 0,60,120", true, "0"},
             {"prompts", "JSON-lines prompt file", true, ""},
             {"from-split", "samples of the generate.split motions (the pipeline's mode)", false, ""},
             {"name", "sample folder name (with --text)", true, "sample"}};
  s.pipeline_flags = {{"from-split", "true"}};
  s.inputs = generate_inputs;
  s.outputs = [](const Config& c) { return std::vector<std::string>{c.in_work_dir(c.generate.output) + "/index.json"}; };
  s.run = [](const Config& c, const StageArgs& a) {
    const std::string mode = checked_mode(a);
    const RankLaunch launch{"generate", c.generate.ranks, c.generate.mpirun, "generate.mpirun",
                            c.in_work_dir(c.generate.output) + "/config.yaml", a.as_argv()};
    return run_on_ranks(c, launch, [&](Communicator& comm) {
      GenerateJob job = make_generate_job(c);
      std::vector<PromptSource> sources;
      const std::vector<PromptSpec> prompts =
          mode == "from-split" ? split_prompts(c.in_work_dir(c.data.output), c.in_work_dir(c.tokenize.output),
                                               c.generate, c.instruct, job.seed, &sources)
                               : cli_prompts(job, a);
      const std::vector<Json> index = generate_sharded(job, prompts, comm);
      if (comm.is_root()) {
        if (mode == "from-split") write_sample_index(job.output_dir, index);
        else report_captions(index, a, job.output_dir);
        const std::string page = report_path(job.output_dir, mode, a);
        write_generate_report(page, index, skeleton_by_name(job.skeleton), job.fps, training_curves_of(c),
                              split_ground_truths(c.in_work_dir(c.data.output), prompts, sources));
        spdlog::info("generate: {} sample(s); open {} to watch them", index.size(), page);
      }
      return kExitOk;
    });
  };
  return s;
}

}  // namespace mg
