#include "trainer/vqvae/vqvae_weights.h"

#include <set>
#include <sstream>

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"

namespace mg {
namespace {

std::string shape_text(const std::vector<int64_t>& s) {
  std::string t = "[";
  for (size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + "]";
}

// Tensors handed to SafetensorsWriter must outlive write(): keep CPU contiguous copies.
struct WriterTensors {
  std::vector<torch::Tensor> keep;
  void add(SafetensorsWriter& w, const std::string& name, const torch::Tensor& t) {
    keep.push_back(t.detach().to(torch::kCPU, torch::kFloat32).contiguous());
    const auto& c = keep.back();
    w.add(name, DType::F32, c.sizes().vec(), c.data_ptr(), size_t(c.numel()) * sizeof(float));
  }
};

void add_reference(SafetensorsWriter& w, WriterTensors& keep, Vqvae& model) {
  for (const auto& [name, t] : vqvae_named_tensors(model)) keep.add(w, name, t);
}

}  // namespace

const std::vector<std::string>& quantizer_state_names() {
  static const std::vector<std::string> names = {
      "vqvae.quantizer.code_sum", "vqvae.quantizer.code_count", "vqvae.quantizer.initialized"};
  return names;
}

std::string WeightMatch::summary() const {
  std::ostringstream s;
  auto list = [&](const char* what, const std::vector<std::string>& v) {
    if (v.empty()) return;
    s << v.size() << " " << what << ":";
    for (size_t i = 0; i < v.size() && i < 6; ++i) s << " " << v[i] << (i + 1 < v.size() ? ";" : "");
    if (v.size() > 6) s << " ...";
    s << " ";
  };
  list("missing", missing);
  list("unexpected", unexpected);
  list("wrong shape or dtype", mismatched);
  std::string t = s.str();
  if (!t.empty()) t.pop_back();
  return t;
}

int weights_feature_dim(const SafetensorsFile& file) {
  const std::string name = "vqvae.encoder.model.0.weight";
  const TensorView* t = file.find(name);
  if (!t) throw bad_input("missing tensor " + name).file(file.path())
              .hint("is this a VQ-VAE weight file with the reference names?");
  if (t->shape.size() != 3 || t->shape[1] < 1)
    throw bad_input("expected shape [width, feature_dim, 3], got " + shape_text(t->shape))
        .file(file.path()).field(name);
  return int(t->shape[1]);
}

WeightMatch match_weights(const SafetensorsFile& file, Vqvae& model,
                          const std::vector<std::string>& extra_ok) {
  WeightMatch m;
  std::set<std::string> known(extra_ok.begin(), extra_ok.end());
  for (const auto& [name, t] : vqvae_named_tensors(model)) {
    known.insert(name);
    const TensorView* v = file.find(name);
    if (!v) { m.missing.push_back(name); continue; }
    if (v->dtype != DType::F32 || v->shape != t.sizes().vec())
      m.mismatched.push_back(name + ": file " + dtype_name(v->dtype) + " " + shape_text(v->shape) +
                             " vs model F32 " + shape_text(t.sizes().vec()));
  }
  for (const auto& v : file.tensors())
    if (!known.count(v.name)) m.unexpected.push_back(v.name);
  return m;
}

void copy_tensor(const SafetensorsFile& file, const std::string& name, torch::Tensor dst) {
  const TensorView& v = file.get(name);
  if (v.dtype != DType::F32 || v.shape != dst.sizes().vec())
    throw bad_input("expected F32 " + shape_text(dst.sizes().vec()) + ", got " +
                    dtype_name(v.dtype) + " " + shape_text(v.shape)).file(file.path()).field(name);
  auto src = torch::from_blob(const_cast<uint8_t*>(v.data), v.shape, torch::kFloat32);
  torch::NoGradGuard no_grad;
  dst.copy_(src);
}

Vqvae load_vqvae(const std::string& path, const VqvaeModelOptions& opts,
                 const torch::Device& device) {
  auto file = SafetensorsFile::open(path);
  Vqvae model(weights_feature_dim(*file), opts);
  WeightMatch m = match_weights(*file, model, quantizer_state_names());
  if (!m.ok())
    throw bad_input("weights do not match the model: " + m.summary()).file(path)
        .hint("the vqvae.model sizes (nb_code, code_dim, width, depth, down_t) must be those "
              "the weights were trained with");
  for (const auto& [name, t] : vqvae_named_tensors(model)) copy_tensor(*file, name, t);
  model->quantizer->initialized = true;
  model->to(device);
  model->eval();
  return model;
}

void save_reference_weights(Vqvae& model, const std::string& path,
                            const std::map<std::string, std::string>& metadata) {
  SafetensorsWriter w;
  WriterTensors keep;
  add_reference(w, keep, model);
  for (const auto& [k, v] : metadata) w.set_metadata(k, v);
  w.write(path);
}

void save_model_state(Vqvae& model, const std::string& path, const std::map<std::string, std::string>& metadata) {
  SafetensorsWriter w;
  WriterTensors keep;
  add_reference(w, keep, model);
  auto& q = *model->quantizer;
  const auto& names = quantizer_state_names();
  keep.add(w, names[0], q.code_sum);
  keep.add(w, names[1], q.code_count);
  keep.add(w, names[2], torch::full({1}, q.initialized ? 1.0f : 0.0f));
  for (const auto& [k, v] : metadata) w.set_metadata(k, v);
  w.write(path);
}

std::map<std::string, std::string> load_model_state(Vqvae& model, const std::string& path) {
  auto file = SafetensorsFile::open(path);
  WeightMatch m = match_weights(*file, model, quantizer_state_names());
  for (const auto& n : quantizer_state_names())
    if (!file->find(n)) m.missing.push_back(n);
  if (!m.ok()) throw bad_input("checkpoint does not match the model: " + m.summary()).file(path);
  for (const auto& [name, t] : vqvae_named_tensors(model)) copy_tensor(*file, name, t);
  auto& q = *model->quantizer;
  const auto& names = quantizer_state_names();
  copy_tensor(*file, names[0], q.code_sum);
  copy_tensor(*file, names[1], q.code_count);
  auto flag = torch::zeros({1});
  copy_tensor(*file, names[2], flag);
  q.initialized = flag.item<float>() != 0.0f;
  return file->metadata();
}

}  // namespace mg
