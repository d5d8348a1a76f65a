#include <filesystem>

#include "core/atomic_file.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/vqvae/tokenize.h"

namespace mg {

Stage make_tokenize_stage() {
  Stage s;
  s.name = "tokenize";
  s.summary = "encode every motion of motions.h5 with the VQ-VAE -> codes.h5";
  s.usage =
      "Encodes every clip of data.output (all splits, mirrored ids included) with the\n"
      "weights at vqvae.weights: frames [0, floor(T/4)*4) of each clip, plus\n"
      "tokenize.augment_crops seeded random crops. Writes tokenize.output (codes.h5) with\n"
      "the sha256 of the weights and of motions.h5.";
  s.in_pipeline = true;
  s.sections = {"vqvae", "tokenize"};
  // Training settings reach tokenize only through the weights, an input.
  s.excluded_keys = {"vqvae.dir", "vqvae.train"};
  s.inputs = [](const Config& c) {
    return std::vector<std::string>{c.in_work_dir(c.data.output), c.in_work_dir(c.vqvae.weights)};
  };
  s.outputs = [](const Config& c) { return std::vector<std::string>{c.in_work_dir(c.tokenize.output)}; };
  s.run = [](const Config& c, const StageArgs&) {
    TokenizeJob job;
    job.motions_path = c.in_work_dir(c.data.output);
    job.weights_path = c.in_work_dir(c.vqvae.weights);
    job.output_path = c.in_work_dir(c.tokenize.output);
    job.model = c.vqvae.model;
    job.opts = c.tokenize;
    job.seed = uint64_t(c.run.seed);
    job.device = c.run.device;
    job.threads = c.run.threads;
    job.config_yaml = dump_config(c);
    const auto parent = std::filesystem::path(job.output_path).parent_path();
    if (!parent.empty()) make_dirs(parent.string());
    TokenizeReport r = run_tokenize(job);
    spdlog::info("tokenize: {} clips -> {} sequences, {} codes ({} skipped), {:.1f} clips/s -> {}",
                 r.clips, r.sequences, r.codes, r.skipped,
                 r.seconds > 0 ? double(r.sequences) / r.seconds : 0.0, job.output_path);
    return 0;
  };
  return s;
}

}  // namespace mg
