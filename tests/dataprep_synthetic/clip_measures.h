#pragma once
// Measurements on (T, 22, 3) clips for the synthetic-dataset tests, written from
// docs/motion-representation.md (#conventions heading, #initial-facing formula, #foot-contacts),
// not from the generator.
#include <cmath>
#include <string>
#include <vector>

#include "dataprep/prepare/raw_clip.h"

namespace mg::test {

inline const double* joint_at(const RawClip& c, int64_t t, int j) {
  return &c.positions[(t * 22 + j) * 3];
}

// Heading of the body at frame t by the initial-facing formula
// (docs/motion-representation.md#initial-facing; radians, from +Z toward +X).
inline double facing(const RawClip& c, int64_t t) {
  const double* lh = joint_at(c, t, 1), *rh = joint_at(c, t, 2);
  const double* ls = joint_at(c, t, 16), *rs = joint_at(c, t, 17);
  const double ax = (rh[0] - lh[0]) + (rs[0] - ls[0]), az = (rh[2] - lh[2]) + (rs[2] - ls[2]);
  return std::atan2(az, -ax);  // fwd = (across.z, 0, -across.x); heading = atan2(fwd.x, fwd.z)
}

// Unwrapped heading change from frame 0 to the last frame.
inline double total_turn(const RawClip& c) {
  double sum = 0, prev = facing(c, 0);
  for (int64_t t = 1; t < c.frames; ++t) {
    double h = facing(c, t), d = h - prev;
    while (d > M_PI) d -= 2 * M_PI;
    while (d < -M_PI) d += 2 * M_PI;
    sum += d;
    prev = h;
  }
  return sum;
}

// Root displacement first -> last frame, in the body frame of frame 0: (left, forward).
inline void body_displacement(const RawClip& c, double* left, double* forward) {
  const double* a = joint_at(c, 0, 0), *b = joint_at(c, c.frames - 1, 0);
  const double dx = b[0] - a[0], dz = b[2] - a[2], h = facing(c, 0);
  *forward = dx * std::sin(h) + dz * std::cos(h);
  *left = dx * std::cos(h) - dz * std::sin(h);
}

// Mean horizontal root speed (m/s at 20 fps).
inline double mean_speed(const RawClip& c) {
  double d = 0;
  for (int64_t t = 1; t < c.frames; ++t) {
    const double* a = joint_at(c, t - 1, 0), *b = joint_at(c, t, 0);
    d += std::hypot(b[0] - a[0], b[2] - a[2]);
  }
  return d * 20.0 / static_cast<double>(c.frames - 1);
}

// Total path length of joint j (metres).
inline double travel(const RawClip& c, int j) {
  double d = 0;
  for (int64_t t = 1; t < c.frames; ++t) {
    const double* a = joint_at(c, t - 1, j), *b = joint_at(c, t, j);
    d += std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                   (b[2] - a[2]) * (b[2] - a[2]));
  }
  return d;
}

// Number of maximal runs of frames where pred(t) holds.
template <typename Pred>
int count_runs(const RawClip& c, Pred&& pred) {
  int runs = 0;
  bool in = false;
  for (int64_t t = 0; t < c.frames; ++t) {
    const bool now = pred(t);
    runs += now && !in;
    in = now;
  }
  return runs;
}

// Repetition count named in the first caption that has one ("once", "twice", "three
// times", "two squats", "a front kick", ...); 0 if none does.
inline int caption_count(const RawClip& c) {
  const std::pair<const char*, int> words[] = {
      {"once", 1}, {"twice", 2}, {"three", 3}, {"four", 4}, {" two ", 2}, {"single", 1},
      {" one ", 1}, {" a front kick", 1}, {" a deep squat", 1}, {" a shallow squat", 1}};
  for (const Caption& cap : c.captions)
    for (const auto& [w, n] : words)
      if ((" " + cap.text + " ").find(w) != std::string::npos) return n;
  return 0;
}

// +1 if every caption that names a side says "left", -1 for "right", 0 if none names one.
inline int caption_side(const RawClip& c) {
  int side = 0;
  for (const Caption& cap : c.captions) {
    const bool l = cap.text.find("left") != std::string::npos;
    const bool r = cap.text.find("right") != std::string::npos;
    if (l != r) side = l ? 1 : -1;
  }
  return side;
}

inline bool captions_say(const RawClip& c, const std::string& word) {
  for (const Caption& cap : c.captions)
    if (cap.text.find(word) != std::string::npos) return true;
  return false;
}

}  // namespace mg::test
