#include "trainer/finetune/checkpoint_io.h"

#include <cstring>

#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"

namespace mg {

namespace {

size_t total_size(const std::vector<FlatParam>& layout) {
  return layout.empty() ? 0 : layout.back().offset + layout.back().numel;
}

// Copies every tensor named prefix+name into dst; rejects extra or misshaped tensors.
void read_flat(const SafetensorsFile& file, const std::vector<FlatParam>& layout,
               const std::string& prefix, float* dst) {
  for (const auto& p : layout) {
    const TensorView& t = file.get(prefix + p.name);
    if (t.dtype != DType::F32 || t.shape != p.shape)
      throw bad_input("tensor has dtype/shape other than F32 of the adapter's shape")
          .file(file.path()).field(t.name)
          .hint("the checkpoint was made with different LoRA settings");
    std::memcpy(dst + p.offset, t.data, p.numel * sizeof(float));
  }
  if (file.tensors().size() != layout.size())
    throw bad_input("has " + std::to_string(file.tensors().size()) + " tensors, expected " +
                    std::to_string(layout.size()))
        .file(file.path());
}

int64_t metadata_int(const SafetensorsFile& file, const std::string& key) {
  auto it = file.metadata().find(key);
  if (it == file.metadata().end()) throw bad_input("missing metadata " + key).file(file.path());
  try {
    return std::stoll(it->second);
  } catch (...) {
    throw bad_input("metadata " + key + " is not an integer").file(file.path());
  }
}

}  // namespace

void write_checkpoint_files(const std::string& dir, const std::vector<FlatParam>& layout,
                            const float* params, const AdamW& optimizer,
                            const TrainerState& state) {
  SafetensorsWriter adapter, moments;
  for (const auto& p : layout) {
    const size_t bytes = p.numel * sizeof(float);
    adapter.add(p.name, DType::F32, p.shape, params + p.offset, bytes);
    moments.add("exp_avg." + p.name, DType::F32, p.shape, optimizer.exp_avg().data() + p.offset, bytes);
    moments.add("exp_avg_sq." + p.name, DType::F32, p.shape,
                optimizer.exp_avg_sq().data() + p.offset, bytes);
  }
  adapter.set_metadata("step", std::to_string(state.step));
  moments.set_metadata("adam_steps", std::to_string(optimizer.steps_taken()));
  adapter.write(dir + "/adapter.safetensors");
  moments.write(dir + "/optimizer.safetensors");
  write_file_atomically(dir + "/trainer_state.json", state.to_json());
}

CheckpointContents read_checkpoint_files(const std::string& dir, const std::vector<FlatParam>& layout) {
  CheckpointContents c;
  const std::string state_path = dir + "/trainer_state.json";
  c.state = TrainerState::from_json(read_file(state_path), state_path);
  const size_t n = total_size(layout);
  c.params.resize(n);
  c.exp_avg.resize(n);
  c.exp_avg_sq.resize(n);
  auto adapter = SafetensorsFile::open(dir + "/adapter.safetensors");
  read_flat(*adapter, layout, "", c.params.data());
  auto moments = SafetensorsFile::open(dir + "/optimizer.safetensors");
  for (const auto& p : layout) {
    const TensorView& m = moments->get("exp_avg." + p.name);
    const TensorView& v = moments->get("exp_avg_sq." + p.name);
    if (m.dtype != DType::F32 || v.dtype != DType::F32 || m.shape != p.shape || v.shape != p.shape)
      throw bad_input("moment tensor has dtype/shape other than F32 of the adapter's shape")
          .file(moments->path()).field(p.name);
    std::memcpy(c.exp_avg.data() + p.offset, m.data, p.numel * sizeof(float));
    std::memcpy(c.exp_avg_sq.data() + p.offset, v.data, p.numel * sizeof(float));
  }
  if (moments->tensors().size() != 2 * layout.size())
    throw bad_input("has " + std::to_string(moments->tensors().size()) + " tensors, expected " +
                    std::to_string(2 * layout.size()))
        .file(moments->path());
  c.adam_steps = metadata_int(*moments, "adam_steps");
  if (metadata_int(*adapter, "step") != c.state.step)
    throw bad_input("adapter step differs from trainer_state.json").file(adapter->path());
  return c;
}

}  // namespace mg
