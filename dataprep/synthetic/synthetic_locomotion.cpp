// Families that move the whole body: walk, run, jump, turn, sidestep.
#include <cmath>

#include "dataprep/synthetic/synthetic_family.h"

namespace mg::synth {
namespace {

// 0 -> 1 in the first `edge` seconds, 1 -> 0 in the last ones: starting and stopping.
double envelope(double t, double duration, double edge) {
  return smoothstep(t / edge) * (1 - smoothstep((t - (duration - edge)) / edge));
}

}  // namespace

void build_walk(Rng& rng, SynthClip* clip) {
  const int pace = rng.pick(3);  // slowly, (normal), quickly
  const bool backward = rng.pick(4) == 0;
  const double v = (pace == 0 ? 0.7 : pace == 1 ? 1.15 : 1.6) * rng.uniform(0.92, 1.08) *
                   (backward ? 0.7 : 1.0);
  const double duration = rng.uniform(3.5, 8.5);
  const double omega = M_PI * (1.5 + 0.2 * pace) * rng.uniform(0.95, 1.05);  // rad/s
  Gait g;
  g.hip = v / (kLegLength * omega);
  g.knee = 0.5 + 0.25 * pace;
  g.arm = 0.7 * g.hip;
  g.elbow = 0.15 + 0.1 * pace;
  Pose start;
  random_start(rng, &start);
  double phi = 0, dist = 0, last = 0;
  render(duration, clip, [&](double t, Pose* p) {
    const double ramp = envelope(t, duration, 0.6), dt = t - last;
    last = t;
    phi += (backward ? -omega : omega) * dt;
    dist += v * ramp * dt;
    Gait now = g;
    now.hip *= ramp, now.knee *= ramp, now.arm *= ramp;
    apply_gait(p, phi, now);
    p->heading = start.heading, p->x = start.x, p->z = start.z;
    advance(p, backward ? start.heading + M_PI : start.heading, dist);
  });
  const std::string dir = backward ? "backward" : "forward";
  const char* adverb[] = {"slowly", "at a normal pace", "quickly"};
  const char* before[] = {"slowly ", "", "quickly "};
  const char* adj[] = {"slow", "steady", "fast"};
  clip->captions = paraphrases(rng, {"a person walks " + dir + " " + adverb[pace] + ".",
                                     "someone " + std::string(before[pace]) + "walks " + dir + ".",
                                     "a person takes " + std::string(adj[pace]) + " steps " + dir + ".",
                                     "the person is walking " + dir + " " + adverb[pace] + "."});
}

void build_run(Rng& rng, SynthClip* clip) {
  const bool fast = rng.pick(2) == 1;  // jogs / runs fast
  const int curve = rng.pick(3) - 1;   // -1 right, 0 straight, +1 left
  const double v = (fast ? 3.2 : 2.2) * rng.uniform(0.92, 1.08);
  const double kappa = curve * rng.uniform(0.45, 0.65);  // heading rate, rad/s
  const double duration = rng.uniform(3.0, 6.5);
  const double omega = M_PI * (fast ? 2.9 : 2.6) * rng.uniform(0.95, 1.05);
  Gait g;
  g.hip = std::min(0.75, v / (kLegLength * omega));
  g.knee = fast ? 1.5 : 1.2;
  g.arm = 0.55;
  g.elbow = 1.4;
  Pose start;
  random_start(rng, &start);
  double phi = 0, last = 0, psi = start.heading, x = start.x, z = start.z;
  render(duration, clip, [&](double t, Pose* p) {
    const double ramp = envelope(t, duration, 0.5), dt = t - last;
    last = t;
    phi += omega * dt;
    psi += kappa * ramp * dt;
    x += v * ramp * dt * std::sin(psi);
    z += v * ramp * dt * std::cos(psi);
    Gait now = g;
    now.hip *= ramp, now.knee *= ramp, now.arm *= ramp;
    apply_gait(p, phi, now);
    turn(p, kSpine1, rot_x(0.15 * ramp));  // lean into the run
    p->heading = psi, p->x = x, p->z = z;
  });
  const std::string verb = fast ? "runs" : "jogs", ing = fast ? "running" : "jogging";
  if (curve == 0) {
    clip->captions = paraphrases(rng, {"a person " + verb + " forward" + (fast ? " fast." : "."),
                                       "someone is " + ing + " straight ahead.",
                                       "a person " + verb + " in a straight line.",
                                       fast ? "someone sprints forward." : "someone jogs forward at an easy pace."});
  } else {
    const std::string s = side_word(curve);
    clip->captions = paraphrases(rng, {"a person " + verb + " forward and curves to the " + s + ".",
                                       "someone is " + ing + " in an arc to the " + s + ".",
                                       "a person " + verb + " while turning " + s + ".",
                                       "someone " + verb + " along a curve bending " + s + "."});
  }
}

void build_jump(Rng& rng, SynthClip* clip) {
  const int n = 1 + rng.pick(3);
  const bool forward = rng.pick(2) == 1;
  const double reach = forward ? rng.uniform(0.5, 0.9) : 0.0, height = rng.uniform(0.15, 0.3);
  const double cycle = 1.25, pad = rng.uniform(0.6, 0.9), duration = 2 * pad + n * cycle;
  Pose start;
  random_start(rng, &start);
  render(duration, clip, [&](double t, Pose* p) {
    const double s = t - pad;
    const int k = std::clamp(static_cast<int>(std::floor(s / cycle)), 0, n - 1);
    const double u = s - k * cycle;  // time within jump k (may be < 0 or > cycle at pads)
    double crouch = 0, flight = 0, w = std::clamp((u - 0.45) / 0.4, 0.0, 1.0);
    if (u < 0.45) crouch = 0.55 * bump(u / 0.45);          // dip, then push off
    else if (u < 0.85) flight = bump(w);                    // airborne
    else crouch = 0.5 * bump((u - 0.85) / 0.4);             // absorb the landing
    apply_squat(p, crouch);
    for (int hip : {kLHip, kRHip}) turn(p, hip, rot_x(-0.25 * flight));
    for (int knee : {kLKnee, kRKnee}) turn(p, knee, rot_x(0.4 * flight));
    for (int sh : {kLShoulder, kRShoulder}) turn(p, sh, rot_x(1.0 * crouch - 1.8 * flight));
    p->heading = start.heading, p->x = start.x, p->z = start.z;
    p->lift = u > 0.45 && u < 0.85 ? height * 4 * w * (1 - w) : 0.0;
    advance(p, start.heading, reach * (k + (s < 0 ? 0.0 : w)));
  });
  const std::string times = times_word(n);
  if (forward)
    clip->captions = paraphrases(rng, {"a person jumps forward " + times + ".",
                                       "someone hops forward " + times + ".",
                                       n == 1 ? "a person leaps forward." : "a person does " + number_word(n) + " jumps forward.",
                                       "a person jumps ahead " + times + " with both feet."});
  else
    clip->captions = paraphrases(rng, {"a person jumps in place " + times + ".",
                                       "someone jumps up and down " + times + ".",
                                       "a person jumps on the spot " + times + ".",
                                       n == 1 ? "someone does a single jump in place." : "someone does " + number_word(n) + " jumps in place."});
}

void build_turn(Rng& rng, SynthClip* clip) {
  const int side = rng.pick(2) == 0 ? 1 : -1;  // +1 left (heading grows), -1 right
  const int kind = rng.pick(3);                // quarter, half, full turn
  const double angle = (kind == 0 ? 0.5 : kind == 1 ? 1.0 : 2.0) * M_PI;
  const double span = 0.8 + angle / M_PI, pad = rng.uniform(0.6, 1.0);
  const double duration = std::max(3.2, 2 * pad + span);
  Pose start;
  random_start(rng, &start);
  render(duration, clip, [&](double t, Pose* p) {
    const double u = (t - pad) / span, env = bump(u);
    const double phi = 2 * M_PI * 1.8 * (t - pad);  // small steps while turning
    const double lift[2] = {std::pow(std::max(0.0, std::sin(phi)), 2) * env,
                            std::pow(std::max(0.0, -std::sin(phi)), 2) * env};
    const int hip[2] = {kLHip, kRHip}, knee[2] = {kLKnee, kRKnee}, ankle[2] = {kLAnkle, kRAnkle};
    for (int k = 0; k < 2; ++k) {
      turn(p, hip[k], rot_x(-0.35 * lift[k]));
      turn(p, knee[k], rot_x(0.7 * lift[k]));
      turn(p, ankle[k], rot_x(-0.35 * lift[k]));
    }
    p->heading = start.heading + side * angle * smoothstep(u);
    p->x = start.x, p->z = start.z;
  });
  const std::string s = side_word(side);
  if (kind == 0)
    clip->captions = paraphrases(rng, {"a person turns to the " + s + ".",
                                       "someone turns ninety degrees to the " + s + ".",
                                       "a person makes a quarter turn to their " + s + "."});
  else if (kind == 1)
    clip->captions = paraphrases(rng, {"a person turns around to the " + s + ".",
                                       "someone does a half turn to the " + s + ".",
                                       "a person turns to the " + s + " to face the opposite direction."});
  else
    clip->captions = paraphrases(rng, {"a person spins around in a full circle to the " + s + ".",
                                       "someone turns all the way around to the " + s + ".",
                                       "a person makes a full turn to the " + s + "."});
}

void build_sidestep(Rng& rng, SynthClip* clip) {
  const int side = rng.pick(2) == 0 ? 1 : -1;  // +1 left (+X of the body)
  const int n = 2 + rng.pick(3);
  const double step = rng.uniform(0.3, 0.45), span = rng.uniform(0.7, 0.9);
  const double pad = rng.uniform(0.5, 0.9), duration = std::max(3.2, 2 * pad + n * span);
  Pose start;
  random_start(rng, &start);
  const int lead_hip = side > 0 ? kLHip : kRHip, trail_hip = side > 0 ? kRHip : kLHip;
  const int lead_knee = side > 0 ? kLKnee : kRKnee, trail_knee = side > 0 ? kRKnee : kLKnee;
  render(duration, clip, [&](double t, Pose* p) {
    const double s = (t - pad) / span;
    const int k = std::clamp(static_cast<int>(std::floor(s)), 0, n - 1);
    const double u = std::clamp(s - k, 0.0, 1.0);
    const double open = u < 0.5 ? bump(2 * u) : 0.0, close = u >= 0.5 ? bump(2 * u - 1) : 0.0;
    // Abduction toward the body's `side`: rot_z(+) moves a foot to +X (left).
    turn(p, lead_hip, rot_z(side * 0.35 * open));
    turn(p, lead_knee, rot_x(0.4 * open));
    turn(p, trail_hip, rot_z(side * 0.25 * close));
    turn(p, trail_knee, rot_x(0.3 * close));
    p->heading = start.heading, p->x = start.x, p->z = start.z;
    const double done = s < 0 ? 0.0 : k + smoothstep(u);
    advance(p, start.heading + side * M_PI / 2, step * done);
  });
  const std::string sd = side_word(side), num = number_word(n);
  clip->captions = paraphrases(rng, {"a person steps sideways to the " + sd + " " + times_word(n) + ".",
                                     "someone takes " + num + " side steps to the " + sd + ".",
                                     "a person shuffles " + num + " steps to their " + sd + ".",
                                     "someone side-steps " + num + " times toward the " + sd + "."});
}

}  // namespace mg::synth
