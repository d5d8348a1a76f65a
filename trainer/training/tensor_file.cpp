#include "trainer/training/tensor_file.h"

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"

namespace mg {

void save_tensors(const std::string& path, const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                  const std::map<std::string, std::string>& metadata) {
  SafetensorsWriter w;
  std::vector<torch::Tensor> host;  // CPU copies alive until write()
  host.reserve(tensors.size());
  for (const auto& [name, t] : tensors) {
    if (t.scalar_type() != torch::kFloat32) throw internal_error("save_tensors: " + name + " is not fp32");
    host.push_back(t.detach().to(torch::kCPU).contiguous());
    w.add(name, DType::F32, host.back().sizes().vec(), host.back().data_ptr(),
          size_t(host.back().numel()) * sizeof(float));
  }
  for (const auto& [k, v] : metadata) w.set_metadata(k, v);
  w.write(path);
}

std::map<std::string, std::string> load_tensors(const std::string& path,
                                                const std::vector<std::pair<std::string, torch::Tensor>>& into) {
  auto file = SafetensorsFile::open(path);
  torch::NoGradGuard no_grad;
  for (const auto& [name, dst] : into) {
    const TensorView& v = file->get(name);
    if (v.dtype != DType::F32 || v.shape != dst.sizes().vec())
      throw bad_input("tensor is " + std::string(dtype_name(v.dtype)) + " of another shape than the model's")
          .file(path).field(name).hint("the checkpoint was made with different model settings");
    auto src = torch::from_blob(const_cast<uint8_t*>(v.data), v.shape, torch::kFloat32);
    torch::Tensor(dst).copy_(src);
  }
  if (file->tensors().size() != into.size())
    throw bad_input("has " + std::to_string(file->tensors().size()) + " tensors, expected " +
                    std::to_string(into.size())).file(path);
  return file->metadata();
}

int64_t metadata_int(const std::map<std::string, std::string>& metadata, const std::string& key,
                     const std::string& path) {
  auto it = metadata.find(key);
  if (it == metadata.end()) throw bad_input("missing metadata " + key).file(path);
  try {
    size_t used = 0;
    const int64_t v = std::stoll(it->second, &used);
    if (used == it->second.size()) return v;
  } catch (const std::exception&) {
  }
  throw bad_input("metadata " + key + " is not an integer: '" + it->second + "'").file(path);
}

}  // namespace mg
