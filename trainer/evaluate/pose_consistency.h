#pragma once
// Recon and Vel for the pose-conditioned tasks (docs/method.md#pose-consistency; the
// public code lacks them, so this is our documented definition). Motions are normalized
// feature sequences (frames, D) stored row-major; one code = 4 frames.
//   velocity v_f = z_{f+1} - z_f, and v_{F-1} = z_{F-1} - z_{F-2};
//   R(s,g) = 1/4 sum_{u<4} |y_{s+u} - x_{g+u}|,  V(s,g) likewise on velocities.
// Initial: R(0,0), V(0,0). Last: R(F^-4, F-4), V(...). Key: for each key code j,
// g = 4j, s* = argmin over generated token windows m of R(4m, g); mean of R and V at s*.
// Prefix (predict: the first n codes given): the mean over j < n of R(4j', 4j) with
// j' = min(j, generated windows - 1), and V likewise. Continuation (predict's generated
// part): the same over the ground truth's windows j >= n (its last window alone when
// the prefix is all of it).
#include <cstdint>
#include <vector>

namespace mg {

struct FeatureSeq {
  const float* data = nullptr;  // (frames, dim)
  int64_t frames = 0;
  int dim = 0;
};

struct PoseError {
  double recon = 0, vel = 0;
};

// Throws mg::Error (BadInput) when a motion is shorter than 4 frames or dims differ.
PoseError initial_pose_error(const FeatureSeq& gen, const FeatureSeq& gt);
PoseError last_pose_error(const FeatureSeq& gen, const FeatureSeq& gt);
PoseError prefix_pose_error(const FeatureSeq& gen, const FeatureSeq& gt, int64_t codes);
PoseError continuation_pose_error(const FeatureSeq& gen, const FeatureSeq& gt, int64_t codes);
PoseError key_pose_error(const FeatureSeq& gen, const FeatureSeq& gt,
                         const std::vector<int64_t>& key_codes);
// In-betweening (initial + last): the mean of the two.
PoseError inbetween_pose_error(const FeatureSeq& gen, const FeatureSeq& gt);

}  // namespace mg
