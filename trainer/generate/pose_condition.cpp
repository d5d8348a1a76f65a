#include "trainer/generate/pose_condition.h"

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "dataprep/bvh/bvh_reader.h"
#include "dataprep/motion/features.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/npy/npy.h"
#include "dataprep/motion/normalization.h"
#include "trainer/vqvae/vqvae_weights.h"

namespace mg {
namespace {

// Features (rows, D), not normalized, from any supported file.
std::vector<float> load_features(const std::string& path, const Skeleton& sk, int64_t& rows) {
  const std::string ext = std::filesystem::path(path).extension().string();
  std::vector<double> joints;
  int64_t frames = 0;
  if (ext == ".bvh") {
    RawClip clip = read_bvh_clip(path);
    if (clip.joints != sk.joints)
      throw bad_input("BVH gives " + std::to_string(clip.joints) + " joints, the model's skeleton has " +
                      std::to_string(sk.joints)).file(path);
    joints = std::move(clip.positions);
    frames = clip.frames;
  } else if (ext == ".npy") {
    NpyArray a = read_npy_real(path, "a condition motion (features or joint positions)");
    if (a.shape.size() == 2 && a.shape[1] == sk.feature_dim) {
      rows = a.shape[0];
      return std::vector<float>(a.data.begin(), a.data.end());
    }
    if (a.shape.size() != 3 || a.shape[1] != sk.joints || a.shape[2] != 3)
      throw bad_input("expected features (T, " + std::to_string(sk.feature_dim) + ") or joints (T, " +
                      std::to_string(sk.joints) + ", 3)").file(path).field("shape");
    joints = std::move(a.data);
    frames = a.shape[0];
  } else {
    throw bad_input("unsupported motion file (expected .npy or .bvh)").file(path);
  }
  const auto& offsets = sk.name == "humanml3d" ? humanml3d_target_offsets()
                                               : target_offsets(sk, std::vector<double>(joints.begin(), joints.begin() + sk.joints * 3));
  ExtractedMotion m = extract_features(joints, frames, sk, offsets, path);
  rows = m.rows;
  return m.features;
}

}  // namespace

std::vector<int64_t> encode_motion_file(const std::string& path, const MotionEncoderSetup& setup) {
  const Skeleton& sk = skeleton_by_name(setup.skeleton);
  int64_t rows = 0;
  std::vector<float> f = load_features(path, sk, rows);
  const int d = setup.model.downsample();
  rows = rows / d * d;
  if (rows < d) throw bad_input("motion shorter than one code (" + std::to_string(d) + " frames)").file(path);
  check_stats(setup.mean, setup.std, sk.feature_dim, setup.vqvae_weights);
  normalize_rows(f.data(), rows, sk.feature_dim, setup.mean, setup.std);
  torch::NoGradGuard no_grad;
  const torch::Device dev(setup.device);
  Vqvae model = load_vqvae(setup.vqvae_weights, setup.model, dev);
  model->eval();
  auto x = torch::from_blob(f.data(), {1, rows, sk.feature_dim}, torch::kFloat32).to(dev);
  auto codes = model->encode(x).to(torch::kCPU).contiguous();
  return std::vector<int64_t>(codes.data_ptr<int64_t>(), codes.data_ptr<int64_t>() + codes.numel());
}

std::vector<int64_t> codes_at_frames(const std::vector<int64_t>& codes,
                                     const std::vector<int64_t>& frames, int downsample,
                                     const std::string& source) {
  if (frames.empty()) throw bad_input("no condition frames given").file(source);
  std::vector<int64_t> idx;
  for (int64_t f : frames) {
    if (f < 0 || f / downsample >= int64_t(codes.size()))
      throw bad_input("frame " + std::to_string(f) + " is outside the clip (" +
                      std::to_string(codes.size() * downsample) + " frames)").file(source).field("frames");
    idx.push_back(f / downsample);
  }
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  std::vector<int64_t> out;
  for (int64_t i : idx) out.push_back(codes[size_t(i)]);
  return out;
}

}  // namespace mg
