// AMASS .npz -> AmassSequence -> joint positions (amass_sequence.h).
#include "dataprep/amass/amass_sequence.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"
#include "core/parallel_for.h"
#include "dataprep/amass/kinematics.h"
#include "dataprep/npy/npz.h"

namespace mg {
namespace {

constexpr int kSmplhPoseValues = 52 * 3;
constexpr double kTargetFps = 20;

void require_finite(const NpzArchive& z, const std::string& key, const std::vector<double>& v, int64_t width) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw bad_input("NaN/Inf at frame " + std::to_string(int64_t(i) / std::max<int64_t>(width, 1)))
          .file(z.label(key)).field("data");
}

std::string normalized_gender(std::string g) {
  g.erase(std::remove_if(g.begin(), g.end(), [](unsigned char c) { return std::isspace(c) || c == 0; }), g.end());
  std::transform(g.begin(), g.end(), g.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return g;
}

}  // namespace

AmassSequence read_amass_sequence(const std::string& path) {
  AmassSequence s;
  read_amass_sequence(path, s);
  return s;
}

void read_amass_sequence(const std::string& path, AmassSequence& s) {
  NpzArchive z(path);
  s.path = path;
  const NpyHeader poses = z.read_real_into("poses", "axis-angle joint rotations (radians)", s.poses);
  if (poses.shape.size() != 2 || poses.shape[1] != kSmplhPoseValues || poses.shape[0] < 1)
    throw bad_input("shape is not (T, 156) with T >= 1").file(z.label("poses")).field("shape")
        .hint(poses.shape.size() == 2 && poses.shape[1] == 165
                  ? "a SMPL-X sequence (165 values a frame): use AMASS's SMPL+H G download"
                  : "AMASS SMPL+H G sequences hold 52 joints x 3 axis-angle values a frame");
  s.frames = poses.shape[0];
  const NpyHeader trans = z.read_real_into("trans", "the root translation (metres)", s.trans);
  if (trans.shape.size() != 2 || trans.shape[1] != 3 || trans.shape[0] != s.frames)
    throw bad_input("shape is not (" + std::to_string(s.frames) + ", 3), the frames of poses")
        .file(z.label("trans")).field("shape");
  const NpyHeader betas = z.read_real_into("betas", "the body shape coefficients", s.betas);
  if (betas.shape.size() != 1)
    throw bad_input("expected a vector of shape coefficients").file(z.label("betas")).field("shape");
  require_finite(z, "poses", s.poses, kSmplhPoseValues);
  require_finite(z, "trans", s.trans, 3);
  require_finite(z, "betas", s.betas, 1);
  const std::string rate_key = z.has("mocap_framerate") || !z.has("mocap_frame_rate") ? "mocap_framerate"
                                                                                      : "mocap_frame_rate";
  NpyArray rate = z.read(rate_key);
  if (rate.size() != 1)
    throw bad_input("expected one number, the capture rate in frames per second").file(z.label(rate_key)).field("shape");
  s.fps = rate.data[0];
  if (!(s.fps >= kTargetFps) || !std::isfinite(s.fps))
    throw bad_input("capture rate " + std::to_string(s.fps) + " fps is below the 20 fps HumanML3D takes")
        .file(z.label(rate_key)).field("data");
  s.gender = normalized_gender(z.read_text("gender"));
  if (s.gender != "male" && s.gender != "female" && s.gender != "neutral")
    throw bad_input("gender '" + s.gender + "' is not male, female or neutral").file(z.label("gender")).field("data");
}

int64_t amass_frame_step(const AmassSequence& s) { return std::max<int64_t>(1, int64_t(s.fps / kTargetFps)); }

std::vector<double> amass_joints(const AmassSequence& s, const BodyModel& m, int joints, int threads,
                                 int64_t* out_frames, int64_t step) {
  if (joints < 1 || joints > m.joints)
    throw internal_error("amass_joints: " + std::to_string(joints) + " joints of a model of " + std::to_string(m.joints));
  const std::vector<double> rest = shaped_rest_joints(m, s.betas);
  if (step <= 0) step = amass_frame_step(s);
  const int64_t T = (s.frames + step - 1) / step, J = joints;
  std::vector<double> out(size_t(T * J * 3));
  constexpr int64_t kChunk = 64;  // frames a task: enough work to amortise the hand-out
  parallel_for((T + kChunk - 1) / kChunk, threads, [&](int64_t chunk) {
    std::vector<double> posed(size_t(J) * 3), global(size_t(J) * 9);
    for (int64_t t = chunk * kChunk; t < std::min(T, (chunk + 1) * kChunk); ++t) {
      const int64_t f = t * step;
      posed_joint_positions(m.parents.data(), int(J), rest.data(), &s.poses[size_t(f * kSmplhPoseValues)],
                            posed.data(), global.data());
      const double* tr = &s.trans[size_t(f * 3)];
      double* o = &out[size_t(t * J * 3)];
      for (int64_t j = 0; j < J; ++j) {  // + trans, then (x, y, z) -> (x, z, y)
        o[3 * j] = posed[size_t(3 * j)] + tr[0];
        o[3 * j + 1] = posed[size_t(3 * j + 2)] + tr[2];
        o[3 * j + 2] = posed[size_t(3 * j + 1)] + tr[1];
      }
    }
  });
  *out_frames = T;
  return out;
}

}  // namespace mg
