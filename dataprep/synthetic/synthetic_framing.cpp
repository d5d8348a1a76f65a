// The uncaptioned lead-in and tail of every synthetic clip, and the idle stances.
#include <algorithm>
#include <cmath>

#include "dataprep/synthetic/synthetic_family.h"

namespace mg::synth {
namespace {

// Longest lead-in and tail (seconds).
constexpr double kMaxLead = 1.2, kMaxTail = 1.2;

using Quat = std::array<double, 4>;  // (w, x, y, z)

Quat to_quat(const rot3::Mat3& m) {
  const double tr = m[0] + m[4] + m[8];
  Quat q;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    q = {0.25 * s, (m[7] - m[5]) / s, (m[2] - m[6]) / s, (m[3] - m[1]) / s};
  } else if (m[0] > m[4] && m[0] > m[8]) {
    const double s = std::sqrt(1.0 + m[0] - m[4] - m[8]) * 2;
    q = {(m[7] - m[5]) / s, 0.25 * s, (m[1] + m[3]) / s, (m[2] + m[6]) / s};
  } else if (m[4] > m[8]) {
    const double s = std::sqrt(1.0 + m[4] - m[0] - m[8]) * 2;
    q = {(m[2] - m[6]) / s, (m[1] + m[3]) / s, 0.25 * s, (m[5] + m[7]) / s};
  } else {
    const double s = std::sqrt(1.0 + m[8] - m[0] - m[4]) * 2;
    q = {(m[3] - m[1]) / s, (m[2] + m[6]) / s, (m[5] + m[7]) / s, 0.25 * s};
  }
  return q;
}

rot3::Mat3 to_mat(const Quat& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

rot3::Mat3 slerp(const rot3::Mat3& a, const rot3::Mat3& b, double w) {
  Quat qa = to_quat(a), qb = to_quat(b);
  double d = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
  if (d < 0) {
    for (double& v : qb) v = -v;
    d = -d;
  }
  Quat q;
  if (d > 0.9995) {
    for (int i = 0; i < 4; ++i) q[i] = qa[i] + w * (qb[i] - qa[i]);
  } else {
    const double th = std::acos(d), s = std::sin(th);
    const double ka = std::sin((1 - w) * th) / s, kb = std::sin(w * th) / s;
    for (int i = 0; i < 4; ++i) q[i] = ka * qa[i] + kb * qb[i];
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& v : q) v /= n;
  return to_mat(q);
}

// `body`'s joint rotations blended towards `stance` by w, keeping body's placement.
Pose blend(const Pose& body, const Pose& stance, double w) {
  Pose p = body;
  for (int j = 1; j < kJ; ++j) p.local[j] = slerp(body.local[j], stance.local[j], w);
  p.lift = body.lift * (1 - w);
  return p;
}

// n frames that hold `stance` and then blend into `towards` (or, reversed, out of it).
std::vector<Pose> transition(const Pose& towards, const Pose& stance, int64_t n, bool into_action) {
  std::vector<Pose> out;
  const int64_t hold = n / 3;
  for (int64_t k = 0; k < n; ++k) {
    const int64_t i = into_action ? k : n - 1 - k;  // frames from the stance end
    const double w = i < hold ? 1.0 : 1.0 - smoothstep(double(i - hold + 1) / double(n - hold + 1));
    out.push_back(blend(towards, stance, w));
  }
  return out;
}

}  // namespace

int64_t action_frames(double duration) {
  const int64_t room = std::lround((kMaxLead + kMaxTail) * kFps);
  return std::clamp<int64_t>(std::lround(duration * kFps), kMinFrames, kMaxFrames - room);
}

Pose idle_pose(Rng& rng) {
  Pose p;
  const double j = 0.15;  // jitter of every angle, radians
  auto jitter = [&] { return rng.uniform(-j, j); };
  switch (rng.pick(7)) {
    case 0:  // relaxed, arms a little out
      turn(&p, kLShoulder, rot_z(0.25 + jitter()));
      turn(&p, kRShoulder, rot_z(-0.25 + jitter()));
      break;
    case 1:  // hands on the hips
      for (int s : {1, -1}) {
        turn(&p, s > 0 ? kLShoulder : kRShoulder, rot_z(s * (0.6 + jitter())));
        turn(&p, s > 0 ? kLElbow : kRElbow, rot_z(s * (-1.7 + jitter())));
      }
      break;
    case 2:  // arms crossed in front of the chest
      for (int s : {1, -1}) {
        turn(&p, s > 0 ? kLShoulder : kRShoulder, rot_x(-0.9 + jitter()));
        turn(&p, s > 0 ? kLElbow : kRElbow, rot_y(s * (1.9 + jitter())));
      }
      break;
    case 3:  // both arms raised forward
      turn(&p, kLShoulder, rot_x(-1.2 + jitter()));
      turn(&p, kRShoulder, rot_x(-1.2 + jitter()));
      break;
    case 4:  // a slight crouch
      apply_squat(&p, 0.3 + jitter());
      break;
    case 5:  // leaning forward, looking down
      turn(&p, kSpine1, rot_x(0.35 + jitter()));
      turn(&p, kNeck, rot_x(0.5 + jitter()));
      break;
    default:  // one hand on the head
      turn(&p, kRShoulder, rot_z(-2.3 + jitter()));
      turn(&p, kRElbow, rot_z(-1.9 + jitter()));
      break;
  }
  turn(&p, kPelvis, rot_z(rng.uniform(-0.08, 0.08)));  // weight on one leg
  return p;
}

std::vector<Pose> frame(Rng& lead, Rng& tail, const std::vector<Pose>& action, double share) {
  std::vector<Pose> poses;
  if (lead.uniform(0, 1) < share)
    poses = transition(action.front(), idle_pose(lead), std::lround(lead.uniform(0.4, kMaxLead) * kFps), true);
  poses.insert(poses.end(), action.begin(), action.end());
  if (tail.uniform(0, 1) < share) {
    const std::vector<Pose> end =
        transition(action.back(), idle_pose(tail), std::lround(tail.uniform(0.4, kMaxTail) * kFps), false);
    poses.insert(poses.end(), end.begin(), end.end());
  }
  return poses;
}

void write_positions(const std::vector<Pose>& poses, RawClip* clip) {
  const int64_t T = std::max<int64_t>(kMinFrames, int64_t(poses.size()));
  clip->frames = T;
  clip->joints = kJ;
  clip->positions.assign(static_cast<size_t>(T) * kJ * 3, 0.0);
  for (int64_t k = 0; k < T; ++k)
    pose_to_positions(poses[size_t(std::min<int64_t>(k, int64_t(poses.size()) - 1))],
                      clip->positions.data() + k * kJ * 3);
}

}  // namespace mg::synth
