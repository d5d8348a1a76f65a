// Forward kinematics of a parsed BVH: channel values -> global joint positions.
#include <cmath>

#include "dataprep/bvh/bvh_file.h"
#include "dataprep/bvh/mat3.h"

namespace mg {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Local rotation and translation of joint `j` in one frame row.
void local_transform(const BvhJoint& j, const double* row, rot3::Mat3* r, rot3::Vec3* t) {
  *r = rot3::identity();
  *t = j.offset;
  bool has_position = false;
  rot3::Vec3 pos{0, 0, 0};
  for (size_t k = 0; k < j.channels.size(); ++k) {
    const double v = row[j.first_channel + static_cast<int>(k)];
    switch (j.channels[k]) {
      case BvhChannel::Xposition: pos[0] = v; has_position = true; break;
      case BvhChannel::Yposition: pos[1] = v; has_position = true; break;
      case BvhChannel::Zposition: pos[2] = v; has_position = true; break;
      case BvhChannel::Xrotation: *r = rot3::mul(*r, rot3::axis_rotation(0, v * kDegToRad)); break;
      case BvhChannel::Yrotation: *r = rot3::mul(*r, rot3::axis_rotation(1, v * kDegToRad)); break;
      case BvhChannel::Zrotation: *r = rot3::mul(*r, rot3::axis_rotation(2, v * kDegToRad)); break;
    }
  }
  // Position channels translate the joint from its OFFSET (the root's OFFSET is zero in
  // the files we know, so either convention gives the same root position there).
  if (has_position) *t = rot3::add(j.offset, pos);
}

}  // namespace

std::vector<double> bvh_global_positions(const BvhMotion& m) {
  const size_t J = m.joints.size();
  std::vector<double> out(static_cast<size_t>(m.frames) * J * 3);
  std::vector<rot3::Mat3> global_r(J);
  std::vector<rot3::Vec3> global_p(J);
  for (int64_t f = 0; f < m.frames; ++f) {
    const double* row = m.values.data() + static_cast<size_t>(f) * m.channels;
    for (size_t j = 0; j < J; ++j) {  // parents precede children (depth-first order)
      rot3::Mat3 r;
      rot3::Vec3 t;
      local_transform(m.joints[j], row, &r, &t);
      const int p = m.joints[j].parent;
      if (p < 0) {
        global_r[j] = r;
        global_p[j] = t;
      } else {
        global_r[j] = rot3::mul(global_r[p], r);
        global_p[j] = rot3::add(global_p[p], rot3::apply(global_r[p], t));
      }
      double* dst = out.data() + (static_cast<size_t>(f) * J + j) * 3;
      dst[0] = global_p[j][0], dst[1] = global_p[j][1], dst[2] = global_p[j][2];
    }
  }
  return out;
}

}  // namespace mg
