#pragma once
// Shared pieces of the action-family builders: rendering a pose function to a RawClip,
// gait and squat leg poses, and caption paraphrases. Internal to dataprep/synthetic.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dataprep/prepare/raw_clip.h"
#include "dataprep/synthetic/synthetic_body.h"

namespace mg::synth {

// Frames are kept in [60, 196]: at least 3 s so every clip survives the 40-row loader
// filter with room to crop, at most the HumanML3D maximum.
constexpr int64_t kMinFrames = 60, kMaxFrames = 196;

// Renders `duration` seconds (clamped to the frame range) by calling pose_at(t, &pose)
// for t = 0, 1/20, ... in order (builders may keep state between calls).
template <typename PoseAt>
void render(double duration, RawClip* clip, PoseAt&& pose_at) {
  const int64_t T = std::clamp<int64_t>(std::lround(duration * kFps), kMinFrames, kMaxFrames);
  clip->frames = T;
  clip->joints = kJ;
  clip->positions.assign(static_cast<size_t>(T) * kJ * 3, 0.0);
  for (int64_t k = 0; k < T; ++k) {
    Pose p;
    pose_at(static_cast<double>(k) / kFps, &p);
    pose_to_positions(p, clip->positions.data() + k * kJ * 3);
  }
}

// 2 or 3 distinct sentences of `options` (which has at least 3) as whole-clip captions.
std::vector<Caption> paraphrases(Rng& rng, const std::vector<std::string>& options);

// Legs, arms and pelvis of a walking/running gait at phase phi (radians; one cycle = two
// steps). `hip` is the hip flexion amplitude, `knee` the swing-leg knee flexion, `arm` the
// arm swing, `elbow` the constant elbow flexion. Running the phase backwards walks
// backwards: the lifted (swing) leg is always the one whose thigh moves with the phase.
struct Gait {
  double hip = 0.3, knee = 0.6, arm = 0.25, elbow = 0.2;
};
// Hip-to-ankle length of the target skeleton (0.39 + 0.43 m, rounded up for the bent
// knee): the stance foot stays put when speed = kLegLength * hip * omega.
constexpr double kLegLength = 0.84;
void apply_gait(Pose* p, double phi, const Gait& g);

// Both legs in a squat of depth c in [0, 1] (thighs forward, shins back, feet flat, the
// ankles staying under the hips) with the torso leaning forward to balance.
void apply_squat(Pose* p, double c);

// Root ground position after moving `distance` metres along heading psi from (x0, z0).
inline void advance(Pose* p, double psi, double distance) {
  p->x += distance * std::sin(psi);
  p->z += distance * std::cos(psi);
}

// The family builders: one clip with its captions; ids and source_file are set by the caller.
void build_walk(Rng& rng, RawClip* clip);
void build_run(Rng& rng, RawClip* clip);
void build_jump(Rng& rng, RawClip* clip);
void build_turn(Rng& rng, RawClip* clip);
void build_sidestep(Rng& rng, RawClip* clip);
void build_wave(Rng& rng, RawClip* clip);
void build_squat(Rng& rng, RawClip* clip);
void build_kick(Rng& rng, RawClip* clip);
void build_punch(Rng& rng, RawClip* clip);
void build_raise_arms(Rng& rng, RawClip* clip);

}  // namespace mg::synth
