#pragma once
// Building blocks of the VQ-VAE recipe that hold state across steps: the AdamW
// optimizer, the checkpoint (save / restore of everything a bit-exact resume needs) and
// metrics.csv.
#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/file_writer.h"
#include "trainer/vqvae/vqvae_model.h"

namespace mg {

// AdamW exactly as torch.optim.AdamW (amsgrad off): decoupled decay, bias-corrected
// moments, eps added to sqrt(v_hat). The step counter is the trainer's global step.
class AdamW {
 public:
  AdamW(std::vector<std::pair<std::string, torch::Tensor>> params, double beta1, double beta2,
        double eps, double weight_decay);
  void zero_grad();
  void step(int64_t t, double lr);  // t = 1-based step number
  // "<name>.exp_avg" / "<name>.exp_avg_sq" for every parameter.
  std::vector<std::pair<std::string, torch::Tensor>> state() const;
  void save(const std::string& path) const;
  void load(const std::string& path);  // strict: every moment present with its shape

 private:
  struct Slot {
    std::string name;
    torch::Tensor param;    // the parameter (any shape S)
    torch::Tensor exp_avg;  // (S) first moment
    torch::Tensor exp_avg_sq;  // (S) second moment
  };
  std::vector<Slot> slots_;
  double beta1_, beta2_, eps_, wd_;
};

// What trainer_state.json holds besides the step.
struct TrainerState {
  int64_t step = 0;
  std::string fingerprint;   // sha256 of what must not change across a resume
  int feature_dim = 0;
};

// One checkpoint directory's files (the CheckpointStore adds MANIFEST.json).
void write_checkpoint_files(const std::string& dir, Vqvae& model, const AdamW& opt,
                            const TrainerState& st);
// Restores model + quantizer state + optimizer from `dir`; returns its trainer state.
// Throws mg::Error (BadInput) naming the file on a damaged or mismatched checkpoint.
TrainerState read_checkpoint(const std::string& dir, Vqvae& model, AdamW& opt);
// Only trainer_state.json (to check the fingerprint before touching the model).
TrainerState read_trainer_state(const std::string& dir);

// metrics.csv: a header line and one row per logged step. Opening for a resumed run
// keeps the rows up to `keep_through_step` (rewritten atomically) and appends after them.
class MetricsCsv {
 public:
  static const std::vector<std::string>& columns();
  MetricsCsv(const std::string& path, int64_t keep_through_step);
  // `values` in the order of columns(); empty strings for absent values.
  void row(const std::vector<std::string>& values);

 private:
  std::unique_ptr<FileWriter> out_;  // appends; a failed write is an io_error (exit 2)
};

}  // namespace mg
