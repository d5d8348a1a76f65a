#include "pipeline/stages/generate_setup.h"

#include <filesystem>

#include "dataprep/h5/motions_file.h"
#include "dataprep/instruct/answer_layout.h"
#include "trainer/training/training_curves.h"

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
  const MotionsFile m = read_motions_index(c.in_work_dir(c.data.output));  // statistics only
  job.mean = m.mean;
  job.std = m.std;
  job.skeleton = m.joints == 21 ? "kit" : "humanml3d";
  job.fps = m.fps;
  job.opts = c.generate;
  job.layouts = AnswerLayouts(c.instruct);
  job.split = condition_split(c.instruct);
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

std::vector<ChartGroup> training_curves_of(const Config& c) {
  const std::pair<const char*, std::string> files[] = {
      {"fine-tuning", c.in_work_dir(c.finetune.output) + "/metrics.csv"},
      {"VQ-VAE", c.in_work_dir(c.vqvae.dir) + "/metrics.csv"},
      {"evaluator", c.in_work_dir(c.evaluate.evaluator) + "/metrics.csv"}};  // a trained one only
  std::vector<ChartGroup> groups;
  for (const auto& [title, path] : files)
    if (std::filesystem::exists(path)) groups.push_back({title, training_charts(read_metrics_csv(path))});
  return groups;
}

}  // namespace mg
