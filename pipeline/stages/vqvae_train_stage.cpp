#include "core/error.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/training/training_curves.h"
#include "trainer/vqvae/vqvae_trainer.h"

namespace mg {

namespace {

// Keys that cannot change the trained weights (logging, validation, checkpoint cadence,
// resume handling). A resume also ignores vqvae.train.steps: the schedule does not
// depend on it, so a run may be extended.
const std::vector<std::string> kNotInResult = {
    "vqvae.dir", "vqvae.weights", "vqvae.train.log_every", "vqvae.train.val_every",
    "vqvae.train.val_max_clips", "vqvae.train.checkpoint_every", "vqvae.train.keep_checkpoints",
    "vqvae.train.resume", "vqvae.train.allow_resume_mismatch"};

// A resume also ignores vqvae.train.conv_algorithm: the checkpoint records the path it
// trained with, and the resume keeps it.
std::string resume_fingerprint(const Config& c) {
  std::vector<std::string> excluded = kNotInResult;
  excluded.push_back("vqvae.train.steps");
  excluded.push_back("vqvae.train.conv_algorithm");
  return result_config_text(c, {"vqvae"}, excluded) + "run.seed: " + std::to_string(c.run.seed) + "\n";
}

}  // namespace

Stage make_vqvae_train_stage() {
  Stage s;
  s.name = "vqvae-train";
  s.summary = "train the motion VQ-VAE on motions.h5 -> vqvae/vqvae.safetensors";
  s.usage =
      "Trains the T2M-GPT motion VQ-VAE (sizes in vqvae.model) on random windows of the\n"
      "train split of data.output, normalized with its /mean and /std. Writes\n"
      "<work_dir>/<vqvae.dir>/{metrics.csv, loss.png, checkpoints/step-N/, LATEST} and the final\n"
      "weights with the reference names at vqvae.weights. Validation (val split) reports\n"
      "feature reconstruction error, MPJPE in metres, codebook usage and perplexity.\n"
      "vqvae.train.vel_loss: velocity (default; SmoothL1 of frame differences) or\n"
      "ric_positions (the reference's term over the root-relative positions slice).\n"
      "SIGTERM/SIGINT: the current step ends, a checkpoint is saved, exit 75; run the\n"
      "same command again to resume (vqvae.train.resume: auto).";
  s.in_pipeline = true;
  s.sections = {"vqvae"};
  s.excluded_keys = kNotInResult;
  s.flags = {{"resume", "auto | never | a checkpoint directory (default: vqvae.train.resume)", true, ""},
             {"stop-after", "stop after this step without exporting, as if killed (0 = off)", true, "0"}};
  s.inputs = [](const Config& c) { return std::vector<std::string>{c.in_work_dir(c.data.output)}; };
  s.outputs = [](const Config& c) { return std::vector<std::string>{c.in_work_dir(c.vqvae.weights)}; };
  s.run = [](const Config& c, const StageArgs& a) {
    VqvaeTrainJob job;
    job.motions_path = c.in_work_dir(c.data.output);
    job.dir = c.in_work_dir(c.vqvae.dir);
    job.weights_path = c.in_work_dir(c.vqvae.weights);
    job.opts = c.vqvae;
    job.seed = uint64_t(c.run.seed);
    job.device = c.run.device;
    job.threads = c.run.threads;
    if (!a.get("resume").empty()) job.opts.train.resume = a.get("resume");
    job.stop_after = a.get_int("stop-after");
    job.config_yaml = dump_config(c);
    job.fingerprint = resume_fingerprint(c);
    VqvaeTrainResult r = train_vqvae(job);
    if (r.stopped_by_signal) {
      spdlog::warn("vqvae-train: run the same command again to resume (exit code {})", kExitStopped);
      return kExitStopped;
    }
    spdlog::info("vqvae-train: steps {}..{}, last loss {:.4f}, val MPJPE {:.4f} m, codebook usage {:.1f}%",
                 r.first_step, r.last_step, r.last_loss, r.val.mpjpe_m, 100 * r.val.usage);
    write_training_curves_png(job.dir + "/metrics.csv", job.dir + "/loss.png");
    return kExitOk;
  };
  return s;
}

}  // namespace mg
