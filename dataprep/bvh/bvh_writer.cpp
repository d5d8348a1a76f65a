// SMPL-22 joint positions -> BVH: rest offsets, swing IK per frame, ZXY Euler channels.
#include "dataprep/bvh/bvh_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/bvh/mat3.h"
#include "dataprep/motion/skeleton.h"

namespace mg {
namespace {

using rot3::Mat3;
using rot3::Vec3;

constexpr int kJ = 22;
constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kEndSiteLength = 0.05;  // metres, along the leaf bone's rest direction

// The two branching joints and the children that define their body frame.
struct Branch {
  int joint, up, left, right;
};
constexpr Branch kBranches[] = {{0, 3, 1, 2}, {9, 12, 13, 14}};

const Branch* branch_of(int j) {
  for (const Branch& b : kBranches)
    if (b.joint == j) return &b;
  return nullptr;
}

Vec3 at(const std::vector<double>& p, int64_t t, int j) {
  const double* q = &p[(t * kJ + j) * 3];
  return {q[0], q[1], q[2]};
}
Vec3 bone(const std::vector<double>& p, int64_t t, int j, int parent) {
  return rot3::sub(at(p, t, j), at(p, t, parent));
}

// Body frame of a branching joint: y = up child, x = left-minus-right made orthogonal,
// z = x cross y (forward when x is left and y up).
Mat3 body_frame(const std::vector<double>& p, int64_t t, const Branch& b) {
  const Vec3 y = rot3::normalized(bone(p, t, b.up, b.joint));
  const Vec3 across = rot3::sub(at(p, t, b.left), at(p, t, b.right));
  const Vec3 x = rot3::normalized(rot3::sub(across, rot3::scale(y, rot3::dot(across, y))));
  return rot3::from_columns(x, y, rot3::cross(x, y));
}

// Decomposes R = Rz(a) Rx(b) Ry(c) into degrees (a, b, c) (the ZXY channel order).
Vec3 euler_zxy(const Mat3& r) {
  const double sb = std::clamp(r[7], -1.0, 1.0);
  const double b = std::asin(sb);
  if (std::fabs(sb) > 1 - 1e-12)  // gimbal lock: put the whole yaw into Z
    return {std::atan2(r[3], r[0]) * kRadToDeg, b * kRadToDeg, 0.0};
  return {std::atan2(-r[1], r[4]) * kRadToDeg, b * kRadToDeg, std::atan2(-r[6], r[8]) * kRadToDeg};
}

void validate(const std::vector<double>& p, int64_t frames, double fps,
              const std::vector<int>& parents) {
  if (frames < 1 || p.size() != static_cast<size_t>(frames) * kJ * 3)
    throw bad_input("BVH writer needs (T, 22, 3) positions with T >= 1; got " +
                    std::to_string(p.size()) + " values for " + std::to_string(frames) + " frames");
  if (!(fps > 0) || !std::isfinite(fps)) throw bad_input("BVH writer: fps must be positive");
  for (size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p[i]))
      throw bad_input("non-finite joint position").row(static_cast<int64_t>(i / (kJ * 3)));
  for (int64_t t = 0; t < frames; ++t)
    for (int j = 1; j < kJ; ++j)
      if (rot3::norm(bone(p, t, j, parents[j])) < 1e-9)
        throw bad_input(std::string("zero-length bone to joint ") + smpl22_bvh_names()[j]).row(t);
}

// One BVH joint of the written hierarchy: an SMPL joint, or a zero-offset helper that
// swings the bone from a branching joint to one SMPL child (`bone_child`).
struct RigJoint {
  std::string name;
  int parent = -1;      // rig index
  int smpl = 0;         // SMPL joint the node sits at
  int bone_child = -1;  // helpers: the SMPL child whose bone they swing
  Vec3 offset{};        // rest offset in the parent's frame (metres)
  std::vector<int> children;  // rig indices
};

struct Rig {
  std::vector<int> parents;     // SMPL parents
  std::vector<RigJoint> joints; // depth-first file order
  std::array<Vec3, kJ> rest{};  // rest offset of each SMPL bone parent -> j
};

// Children of a branching joint other than its "up" child need a helper: the body frame
// fixes the up bone exactly but the side bones only when they move rigidly with it.
bool needs_helper(int j, const std::vector<int>& parents) {
  const Branch* b = j > 0 ? branch_of(parents[j]) : nullptr;
  return b && b->up != j;
}

void add_subtree(Rig* rig, const std::vector<std::vector<int>>& kids, int j, int parent) {
  if (needs_helper(j, rig->parents)) {
    RigJoint h;
    h.name = std::string(smpl22_bvh_names()[j]) + "Root";
    h.parent = parent, h.smpl = rig->parents[j], h.bone_child = j;
    rig->joints.push_back(h);
    parent = static_cast<int>(rig->joints.size()) - 1;
    rig->joints[h.parent].children.push_back(parent);
  }
  RigJoint r;
  r.name = smpl22_bvh_names()[j];
  r.parent = parent, r.smpl = j, r.offset = j > 0 ? rig->rest[j] : Vec3{0, 0, 0};
  rig->joints.push_back(r);
  const int self = static_cast<int>(rig->joints.size()) - 1;
  if (parent >= 0) rig->joints[parent].children.push_back(self);
  for (int c : kids[j]) add_subtree(rig, kids, c, self);
}

Rig make_rig(const std::vector<double>& p) {
  Rig rig;
  rig.parents = humanml3d_skeleton().parents;
  std::vector<std::vector<int>> kids(kJ);
  for (int j = 1; j < kJ; ++j) kids[rig.parents[j]].push_back(j);
  for (int j = 1; j < kJ; ++j) {
    const Branch* b = branch_of(rig.parents[j]);
    const Vec3 v = bone(p, 0, j, rig.parents[j]);
    rig.rest[j] = b ? rot3::apply(rot3::transpose(body_frame(p, 0, *b)), v)
                    : rot3::scale(smpl22_rest_direction()[j], rot3::norm(v));
  }
  add_subtree(&rig, kids, 0, -1);
  return rig;
}

// Swing G = gp * between(rest, gp^T bone): the bone's rotation relative to its parent's
// frame, so limbs follow the body's turn instead of twisting.
Mat3 swing(const Mat3& gp, const Vec3& rest, const Vec3& bone_now) {
  return rot3::mul(gp, rot3::between(rest, rot3::apply(rot3::transpose(gp), bone_now)));
}

// Local rotations (ZXY degrees) of every rig joint in frame t, rig order.
std::vector<Vec3> frame_rotations(const Rig& rig, const std::vector<double>& p, int64_t t) {
  std::vector<Mat3> global(rig.joints.size());
  std::vector<Vec3> euler(rig.joints.size());
  for (size_t i = 0; i < rig.joints.size(); ++i) {  // parents precede children
    const RigJoint& r = rig.joints[i];
    const Mat3 gp = r.parent < 0 ? rot3::identity() : global[r.parent];
    const RigJoint* only = r.children.size() == 1 ? &rig.joints[r.children[0]] : nullptr;
    if (r.bone_child >= 0) {
      global[i] = swing(gp, rig.rest[r.bone_child], bone(p, t, r.bone_child, r.smpl));
    } else if (const Branch* b = branch_of(r.smpl)) {
      global[i] = body_frame(p, t, *b);
    } else if (only && only->bone_child < 0) {
      global[i] = swing(gp, only->offset, bone(p, t, only->smpl, r.smpl));
    } else {
      global[i] = gp;  // leaf: its rotation moves nothing
    }
    euler[i] = euler_zxy(rot3::mul(rot3::transpose(gp), global[i]));
  }
  return euler;
}

void append(std::string* s, const char* fmt, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  *s += buf;
}

void write_joint(const Rig& rig, int i, int depth, std::string* s) {
  const RigJoint& r = rig.joints[i];
  const std::string ind(depth, '\t');
  *s += ind + (i == 0 ? "ROOT " : "JOINT ") + r.name + "\n" + ind + "{\n";
  append(s, (ind + "\tOFFSET %.6f %.6f %.6f\n").c_str(), r.offset[0], r.offset[1], r.offset[2]);
  *s += ind + (i == 0 ? "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                      : "\tCHANNELS 3 Zrotation Xrotation Yrotation\n");
  for (int c : r.children) write_joint(rig, c, depth + 1, s);
  if (r.children.empty()) {
    const Vec3 e = rot3::scale(smpl22_rest_direction()[r.smpl], kEndSiteLength);
    *s += ind + "\tEnd Site\n" + ind + "\t{\n";
    append(s, (ind + "\t\tOFFSET %.6f %.6f %.6f\n").c_str(), e[0], e[1], e[2]);
    *s += ind + "\t}\n";
  }
  *s += ind + "}\n";
}

}  // namespace

std::string smpl22_to_bvh(const std::vector<double>& positions, int64_t frames, double fps) {
  validate(positions, frames, fps, humanml3d_skeleton().parents);
  const Rig rig = make_rig(positions);
  std::string s = "HIERARCHY\n";
  write_joint(rig, 0, 0, &s);  // rig order is the file's depth-first order
  s += "MOTION\nFrames: " + std::to_string(frames) + "\n";
  append(&s, "Frame Time: %.8f\n", 1.0 / fps, 0, 0);
  s.reserve(s.size() + static_cast<size_t>(frames) * rig.joints.size() * 3 * 11);
  for (int64_t t = 0; t < frames; ++t) {
    const std::vector<Vec3> euler = frame_rotations(rig, positions, t);
    const Vec3 root = at(positions, t, 0);
    append(&s, "%.6f %.6f %.6f", root[0], root[1], root[2]);
    for (const Vec3& e : euler) append(&s, " %.6f %.6f %.6f", e[0], e[1], e[2]);
    s += "\n";
  }
  return s;
}

void write_bvh(const std::string& path, const std::vector<double>& positions, int64_t frames,
               double fps) {
  try {
    write_file_atomically(path, smpl22_to_bvh(positions, frames, fps));
  } catch (Error& e) {
    if (e.file_path().empty()) e.file(path);
    throw;
  }
}

}  // namespace mg
