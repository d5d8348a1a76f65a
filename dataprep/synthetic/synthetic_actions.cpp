// Families that act in place: wave, squat, kick, punch, raise arms.
#include <cmath>

#include "dataprep/synthetic/synthetic_family.h"

namespace mg::synth {
namespace {

// Repetition k of n and the time u in [0, 1] within it, for reps of `span` s after `pad`.
void rep_at(double t, double pad, double span, int n, int* k, double* u) {
  const double s = (t - pad) / span;
  *k = std::clamp(static_cast<int>(std::floor(s)), 0, n - 1);
  *u = std::clamp(s - *k, 0.0, 1.0);
}

}  // namespace

void build_wave(Rng& rng, SynthClip* clip) {
  const int side = rng.pick(2) == 0 ? 1 : -1;  // +1 left hand
  const int n = 2 + rng.pick(3);
  const double freq = rng.uniform(1.5, 2.2), pad = rng.uniform(0.4, 0.8);
  const double waving = n / freq, duration = std::max(3.2, 2 * pad + 1.2 + waving);
  const int shoulder = side > 0 ? kLShoulder : kRShoulder, elbow = side > 0 ? kLElbow : kRElbow;
  Pose start;
  random_start(rng, &start);
  render(duration, clip, [&](double t, Pose* p) {
    const double up = smoothstep((t - pad) / 0.6) * (1 - smoothstep((t - pad - 0.6 - waving) / 0.6));
    const double in_wave = t > pad + 0.6 && t < pad + 0.6 + waving ? 1.0 : 0.0;
    const double swing = in_wave * std::sin(2 * M_PI * freq * (t - pad - 0.6));
    // Upper arm out to the side, forearm up (both about the body's Z axis), the hand
    // swinging side to side in the frontal plane.
    turn(p, shoulder, rot_z(side * 1.45 * up));
    turn(p, elbow, rot_z(side * (1.55 * up + 0.45 * swing)));
    p->heading = start.heading, p->x = start.x, p->z = start.z;
  });
  const std::string s = side_word(side), times = times_word(n);
  clip->captions = paraphrases(rng, {"someone waves with the " + s + " hand " + times + ".",
                                     "a person raises the " + s + " hand and waves " + times + ".",
                                     "a person waves hello with their " + s + " arm " + times + ".",
                                     "the person lifts their " + s + " arm and waves it " + times + "."});
}

void build_squat(Rng& rng, SynthClip* clip) {
  const int n = 1 + rng.pick(3);
  const bool deep = rng.pick(2) == 1;
  const double depth = deep ? rng.uniform(0.85, 1.0) : rng.uniform(0.4, 0.5);
  const double span = rng.uniform(1.6, 2.2), pad = rng.uniform(0.5, 0.9);
  const double duration = std::max(3.2, 2 * pad + n * span);
  Pose start;
  random_start(rng, &start);
  render(duration, clip, [&](double t, Pose* p) {
    int k;
    double u;
    rep_at(t, pad, span, n, &k, &u);
    const double c = depth * bump(u);
    apply_squat(p, c);
    for (int sh : {kLShoulder, kRShoulder}) turn(p, sh, rot_x(-1.3 * c));  // arms forward
    p->heading = start.heading, p->x = start.x, p->z = start.z;
  });
  const std::string times = times_word(n), num = number_word(n);
  const std::string kind = deep ? "deep" : "shallow";
  const std::string plural = n == 1 ? "squat" : "squats";
  clip->captions = paraphrases(rng, {"a person does " + (n == 1 ? std::string("a") : num) + " " + kind + " " + plural + ".",
                                     deep ? "someone squats down low " + times + "." : "someone bends the knees slightly " + times + ".",
                                     "a person squats " + std::string(deep ? "deeply " : "a little ") + times + ".",
                                     "the person crouches " + std::string(deep ? "all the way down" : "down a bit") + " and stands up " + times + "."});
}

void build_kick(Rng& rng, SynthClip* clip) {
  const int side = rng.pick(2) == 0 ? 1 : -1;  // +1 left leg
  const int n = 1 + rng.pick(2);
  const double span = rng.uniform(1.2, 1.4), pad = rng.uniform(0.6, 1.0);
  const double height = rng.uniform(0.85, 1.1), duration = std::max(3.2, 2 * pad + n * span);
  const int hip = side > 0 ? kLHip : kRHip, knee = side > 0 ? kLKnee : kRKnee;
  const int support_knee = side > 0 ? kRKnee : kLKnee;
  const int same_arm = side > 0 ? kLShoulder : kRShoulder, other_arm = side > 0 ? kRShoulder : kLShoulder;
  Pose start;
  random_start(rng, &start);
  render(duration, clip, [&](double t, Pose* p) {
    int k;
    double u;
    rep_at(t, pad, span, n, &k, &u);
    const double b = bump(u), chamber = std::pow(std::sin(2 * M_PI * u), 2);
    // Knee up (chamber, u = 1/4), snap the shin out (u = 1/2), chamber again, step down.
    turn(p, hip, rot_x(-1.3 * height * b));
    turn(p, knee, rot_x(1.7 * chamber));
    turn(p, support_knee, rot_x(0.15 * b));
    turn(p, kSpine1, rot_x(-0.25 * b));  // lean back against the kick
    turn(p, other_arm, rot_x(-0.5 * b));
    turn(p, same_arm, rot_x(0.4 * b));
    p->heading = start.heading, p->x = start.x, p->z = start.z;
  });
  const std::string s = side_word(side), times = times_word(n);
  clip->captions = paraphrases(rng, {"a person kicks with the " + s + " leg " + times + ".",
                                     "someone kicks forward with their " + s + " foot " + times + ".",
                                     n == 1 ? "a person does a front kick with the " + s + " leg." : "a person does two front kicks with the " + s + " leg.",
                                     "the person lifts the " + s + " knee and kicks " + times + "."});
}

void build_punch(Rng& rng, SynthClip* clip) {
  const int mode = rng.pick(3);  // 0 left, 1 right, 2 alternating
  const int n = mode == 2 ? 2 * (1 + rng.pick(2)) : 1 + rng.pick(4);
  const double span = rng.uniform(0.55, 0.7), pad = rng.uniform(0.6, 0.9);
  const double duration = std::max(3.2, 2 * pad + 0.8 + n * span);
  Pose start;
  random_start(rng, &start);
  render(duration, clip, [&](double t, Pose* p) {
    const double guard = smoothstep((t - pad) / 0.4) * (1 - smoothstep((t - pad - 0.4 - n * span) / 0.4));
    int k;
    double u;
    rep_at(t, pad + 0.4, span, n, &k, &u);
    const double e = t > pad + 0.4 && t < pad + 0.4 + n * span ? bump(u) : 0.0;
    const int side = mode == 0 ? 1 : mode == 1 ? -1 : (k % 2 == 0 ? -1 : 1);  // alternate R, L
    for (int s : {1, -1}) {
      const double ext = s == side ? e : 0.0;
      turn(p, s > 0 ? kLShoulder : kRShoulder, rot_x(-(0.5 + 1.05 * ext) * guard));
      turn(p, s > 0 ? kLElbow : kRElbow, rot_x(-2.0 * (1 - ext) * guard));
    }
    turn(p, kSpine1, rot_y(-side * 0.25 * e));  // the punching shoulder comes forward
    p->heading = start.heading, p->x = start.x, p->z = start.z;
  });
  const std::string times = times_word(n), num = number_word(n);
  if (mode == 2) {
    clip->captions = paraphrases(rng, {"a person throws " + num + " punches, alternating left and right.",
                                       "someone punches with both fists in turn " + times + ".",
                                       "a person boxes, alternating hands, " + num + " punches."});
  } else {
    const std::string s = side_word(mode == 0 ? 1 : -1);
    clip->captions = paraphrases(rng, {"a person punches forward with the " + s + " hand " + times + ".",
                                       n == 1 ? "someone throws one punch with their " + s + " fist." : "someone throws " + num + " punches with their " + s + " fist.",
                                       "a person boxes, punching " + times + " with the " + s + " arm."});
  }
}

void build_raise_arms(Rng& rng, SynthClip* clip) {
  const bool overhead = rng.pick(2) == 1;  // overhead / out to the sides
  const int n = 1 + rng.pick(3);
  const double span = rng.uniform(1.6, 2.0), pad = rng.uniform(0.5, 0.9);
  const double duration = std::max(3.2, 2 * pad + n * span);
  Pose start;
  random_start(rng, &start);
  render(duration, clip, [&](double t, Pose* p) {
    int k;
    double u;
    rep_at(t, pad, span, n, &k, &u);
    const double a = smoothstep(u / 0.35) * (1 - smoothstep((u - 0.65) / 0.35));  // up, hold, down
    if (overhead) {
      for (int sh : {kLShoulder, kRShoulder}) turn(p, sh, rot_x(-2.9 * a));
    } else {
      turn(p, kLShoulder, rot_z(1.5 * a));
      turn(p, kRShoulder, rot_z(-1.5 * a));
    }
    p->heading = start.heading, p->x = start.x, p->z = start.z;
  });
  const std::string times = times_word(n);
  if (overhead)
    clip->captions = paraphrases(rng, {"a person raises both arms above the head " + times + ".",
                                       "someone lifts both arms overhead " + times + ".",
                                       "a person reaches up with both hands " + times + "."});
  else
    clip->captions = paraphrases(rng, {"a person raises both arms out to the sides " + times + ".",
                                       "someone lifts the arms sideways to shoulder height " + times + ".",
                                       "a person spreads both arms out to the sides " + times + "."});
}

}  // namespace mg::synth
