// Shared poses of the action families (random start, gait, squat) and caption paraphrases.
#include <cmath>

#include "dataprep/synthetic/synthetic_family.h"

namespace mg::synth {

void random_start(Rng& rng, Pose* p) {
  p->heading = rng.uniform(-M_PI, M_PI);
  p->x = rng.uniform(-1, 1);
  p->z = rng.uniform(-1, 1);
}

std::vector<Caption> paraphrases(Rng& rng, const std::vector<std::string>& options) {
  std::vector<std::string> pool = options;
  const int want = std::min<int>(2 + rng.pick(2), static_cast<int>(pool.size()));
  std::vector<Caption> out;
  for (int k = 0; k < want; ++k) {  // partial Fisher-Yates: distinct sentences
    const int i = k + rng.pick(static_cast<int>(pool.size()) - k);
    std::swap(pool[k], pool[i]);
    out.push_back(Caption{pool[k], "", 0.0, 0.0});
  }
  return out;
}

void apply_gait(Pose* p, double phi, const Gait& g) {
  const double s = std::sin(phi), c = std::cos(phi);
  const double thigh[2] = {g.hip * s, -g.hip * s};  // forward flexion, left / right
  // A thigh swings forward while its phase derivative is positive: that leg is lifted.
  const double lift[2] = {std::pow(std::max(0.0, c), 2), std::pow(std::max(0.0, -c), 2)};
  const int hip[2] = {kLHip, kRHip}, knee[2] = {kLKnee, kRKnee}, ankle[2] = {kLAnkle, kRAnkle};
  for (int side = 0; side < 2; ++side) {
    const double bend = 0.05 + g.knee * lift[side];
    turn(p, hip[side], rot_x(-thigh[side]));
    turn(p, knee[side], rot_x(bend));
    turn(p, ankle[side], rot_x(0.7 * (thigh[side] - bend)));  // keeps the foot near level
  }
  // Arms swing against the legs of their side; pelvis and spine counter-rotate.
  turn(p, kLShoulder, rot_x(g.arm * s));
  turn(p, kRShoulder, rot_x(-g.arm * s));
  turn(p, kLElbow, rot_x(-g.elbow));
  turn(p, kRElbow, rot_x(-g.elbow));
  turn(p, kPelvis, rot_y(-0.3 * thigh[0]));
  turn(p, kSpine1, rot_y(0.2 * thigh[0]));
}

void apply_squat(Pose* p, double c) {
  // Thigh forward h, knee k: the shin's global pitch is k - h, so the ankle stays below the
  // hip when 0.39 sin h = 0.43 sin(k - h) (h = 1.2c, k = 2.2c does it), and an ankle
  // rotation of h - k keeps the foot flat.
  const double h = 1.2 * c, k = 2.2 * c;
  for (int hip : {kLHip, kRHip}) turn(p, hip, rot_x(-h));
  for (int knee : {kLKnee, kRKnee}) turn(p, knee, rot_x(k));
  for (int ankle : {kLAnkle, kRAnkle}) turn(p, ankle, rot_x(h - k));
  turn(p, kSpine1, rot_x(0.5 * c));
}

}  // namespace mg::synth
