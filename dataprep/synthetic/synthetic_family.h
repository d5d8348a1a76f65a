#pragma once
// Shared pieces of the action-family builders: rendering a pose function to poses,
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

// Frames the action takes: `duration` seconds, leaving room for the longest framing.
int64_t action_frames(double duration);

// What a family builder produces: the captioned action, one pose per frame at 20 fps.
struct SynthClip {
  std::vector<Pose> action;
  std::vector<Caption> captions;
};

// Renders `duration` seconds by calling pose_at(t, &pose) for t = 0, 1/20, ... in order
// (builders may keep state between calls).
template <typename PoseAt>
void render(double duration, SynthClip* clip, PoseAt&& pose_at) {
  const int64_t T = action_frames(duration);
  clip->action.assign(static_cast<size_t>(T), Pose());
  for (int64_t k = 0; k < T; ++k) pose_at(static_cast<double>(k) / kFps, &clip->action[static_cast<size_t>(k)]);
}

// The poses of a clip: `action` framed by an uncaptioned lead-in drawn from `lead` and a
// tail drawn from `tail` (two streams, so that copies of a clip can share one and differ
// in the other). With probability `share` each, the clip starts in a random idle pose (hands on
// hips, arms crossed, a slight crouch, ...) that blends into the action, and ends by
// blending into another. Captions never mention them, so the text says nothing about the
// first and last poses and a pose condition adds measurable information
// (docs/method.md#the-demo-dataset). Returns `action` itself when share is 0.
std::vector<Pose> frame(Rng& lead, Rng& tail, const std::vector<Pose>& action, double share);

// Forward kinematics of every pose into the clip (at least kMinFrames frames: the last
// pose is held when fewer).
void write_positions(const std::vector<Pose>& poses, RawClip* clip);

// A random heading and ground position: neither appears in captions (prepare
// canonicalizes them away, docs/motion-representation.md#floor-and-origin, #initial-facing).
void random_start(Rng& rng, Pose* p);

// The caption word of a side: +1 left, -1 right.
inline const char* side_word(int side) { return side > 0 ? "left" : "right"; }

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

// A random idle pose (uncaptioned): one of several stances with small jitter.
Pose idle_pose(Rng& rng);

// Root ground position after moving `distance` metres along heading psi from (x0, z0).
inline void advance(Pose* p, double psi, double distance) {
  p->x += distance * std::sin(psi);
  p->z += distance * std::cos(psi);
}

// The family builders: one clip with its captions; ids and source_file are set by the caller.
void build_walk(Rng& rng, SynthClip* clip);
void build_run(Rng& rng, SynthClip* clip);
void build_jump(Rng& rng, SynthClip* clip);
void build_turn(Rng& rng, SynthClip* clip);
void build_sidestep(Rng& rng, SynthClip* clip);
void build_wave(Rng& rng, SynthClip* clip);
void build_squat(Rng& rng, SynthClip* clip);
void build_kick(Rng& rng, SynthClip* clip);
void build_punch(Rng& rng, SynthClip* clip);
void build_raise_arms(Rng& rng, SynthClip* clip);

}  // namespace mg::synth
