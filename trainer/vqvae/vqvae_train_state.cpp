#include "trainer/vqvae/vqvae_train_state.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "trainer/vqvae/vqvae_weights.h"

namespace mg {
namespace fs = std::filesystem;

AdamW::AdamW(std::vector<std::pair<std::string, torch::Tensor>> params, double beta1,
             double beta2, double eps, double weight_decay)
    : beta1_(beta1), beta2_(beta2), eps_(eps), wd_(weight_decay) {
  for (auto& [name, p] : params)
    slots_.push_back({name, p, torch::zeros_like(p), torch::zeros_like(p)});
}

void AdamW::zero_grad() {
  for (auto& s : slots_)
    if (s.param.grad().defined()) s.param.mutable_grad().zero_();
}

void AdamW::step(int64_t t, double lr) {
  torch::NoGradGuard no_grad;
  const double bc1 = 1.0 - std::pow(beta1_, double(t));
  const double bc2 = 1.0 - std::pow(beta2_, double(t));
  for (auto& s : slots_) {
    const auto& g = s.param.grad();
    if (!g.defined()) continue;
    s.param.mul_(1.0 - lr * wd_);
    s.exp_avg.mul_(beta1_).add_(g, 1.0 - beta1_);
    s.exp_avg_sq.mul_(beta2_).addcmul_(g, g, 1.0 - beta2_);
    auto denom = (s.exp_avg_sq.sqrt() / std::sqrt(bc2)).add_(eps_);
    s.param.addcdiv_(s.exp_avg, denom, -lr / bc1);
  }
}

std::vector<std::pair<std::string, torch::Tensor>> AdamW::state() const {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& s : slots_) {
    out.emplace_back(s.name + ".exp_avg", s.exp_avg);
    out.emplace_back(s.name + ".exp_avg_sq", s.exp_avg_sq);
  }
  return out;
}

void AdamW::save(const std::string& path) const {
  SafetensorsWriter w;
  std::vector<torch::Tensor> keep;  // CPU copies alive until write()
  for (const auto& [name, t] : state()) {
    keep.push_back(t.detach().to(torch::kCPU).contiguous());
    w.add(name, DType::F32, keep.back().sizes().vec(), keep.back().data_ptr(),
          size_t(keep.back().numel()) * sizeof(float));
  }
  w.write(path);
}

void AdamW::load(const std::string& path) {
  auto file = SafetensorsFile::open(path);
  for (auto& [name, t] : state()) copy_tensor(*file, name, t);
  if (file->tensors().size() != slots_.size() * 2)
    throw bad_input("expected " + std::to_string(slots_.size() * 2) + " moment tensors, found " +
                    std::to_string(file->tensors().size())).file(path);
}

void write_checkpoint_files(const std::string& dir, Vqvae& model, const AdamW& opt,
                            const TrainerState& st) {
  save_model_state(model, dir + "/model.safetensors");
  opt.save(dir + "/optimizer.safetensors");
  Json j = Json::object();
  j["step"] = st.step;
  j["fingerprint"] = st.fingerprint;
  j["feature_dim"] = st.feature_dim;
  write_file_atomically(dir + "/trainer_state.json", j.dump(2) + "\n");
}

TrainerState read_trainer_state(const std::string& dir) {
  const std::string path = dir + "/trainer_state.json";
  Json j = Json::parse(read_file(path), path);
  TrainerState st;
  st.step = j.at("step").as_int("step");
  st.fingerprint = j.at("fingerprint").as_string("fingerprint");
  st.feature_dim = int(j.at("feature_dim").as_int("feature_dim"));
  if (st.step < 0) throw bad_input("negative step").file(path).field("step");
  return st;
}

TrainerState read_checkpoint(const std::string& dir, Vqvae& model, AdamW& opt) {
  TrainerState st = read_trainer_state(dir);
  load_model_state(model, dir + "/model.safetensors");
  opt.load(dir + "/optimizer.safetensors");
  return st;
}

const std::vector<std::string>& MetricsCsv::columns() {
  static const std::vector<std::string> c = {
      "step", "loss", "recon", "commit", "vel", "perplexity", "lr", "windows_per_s",
      "val_recon", "val_mpjpe_m", "val_usage", "val_perplexity"};
  return c;
}

MetricsCsv::MetricsCsv(const std::string& path, int64_t keep_through_step) {
  std::string header;
  for (const auto& c : columns()) header += (header.empty() ? "" : ",") + c;
  std::string kept = header + "\n";
  std::error_code ec;
  if (keep_through_step > 0 && fs::exists(path, ec)) {
    // A killed run may have logged steps after its last checkpoint: drop them, the
    // resumed run logs them again.
    std::istringstream in(read_file(path));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      char* end = nullptr;
      const long long step = std::strtoll(line.c_str(), &end, 10);
      // A torn last line (killed mid-write) does not parse as "<step>,": drop it too.
      if (end && *end == ',' && step <= keep_through_step) kept += line + "\n";
    }
  }
  write_file_atomically(path, kept);
  out_ = std::make_unique<FileWriter>(path, FileWriter::Mode::Append);
}

void MetricsCsv::row(const std::vector<std::string>& values) {
  std::string line;
  for (size_t i = 0; i < values.size(); ++i) line += (i ? "," : "") + values[i];
  out_->write(line + "\n");
}

}  // namespace mg
