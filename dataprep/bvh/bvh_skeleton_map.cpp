// The joint-map profiles of bvh_reader.h (table there) and the profile matcher.
#include <algorithm>

#include "core/error.h"
#include "dataprep/bvh/bvh_reader.h"
#include "dataprep/bvh/bvh_writer.h"

namespace mg {
namespace {

// One SMPL joint of a profile: BVH joint a, or lerp(a, b, w).
struct Source {
  const char* a;
  const char* b;  // nullptr: the joint a itself
  double w;
};

struct Profile {
  const char* name;
  double default_scale;
  std::array<Source, 22> joints;
};

const std::vector<Profile>& profiles() {
  static const std::vector<Profile> kProfiles = [] {
    std::vector<Profile> p;
    p.push_back({"cmu_max", kCmuBvhScale,
                 {{{"Hips", nullptr, 0}, {"LeftHip", nullptr, 0}, {"RightHip", nullptr, 0},
                   {"Chest", nullptr, 0}, {"LeftKnee", nullptr, 0}, {"RightKnee", nullptr, 0},
                   {"Chest", "Chest2", 0.7}, {"LeftAnkle", nullptr, 0},
                   {"RightAnkle", nullptr, 0}, {"Chest2", nullptr, 0}, {"LeftToe", nullptr, 0},
                   {"RightToe", nullptr, 0}, {"Neck", nullptr, 0},
                   {"LeftCollar", "LeftShoulder", 0.5}, {"RightCollar", "RightShoulder", 0.5},
                   {"Head", nullptr, 0}, {"LeftShoulder", nullptr, 0},
                   {"RightShoulder", nullptr, 0}, {"LeftElbow", nullptr, 0},
                   {"RightElbow", nullptr, 0}, {"LeftWrist", nullptr, 0},
                   {"RightWrist", nullptr, 0}}}});
    p.push_back({"cmu_mb", kCmuBvhScale,
                 {{{"Hips", nullptr, 0}, {"LeftUpLeg", nullptr, 0}, {"RightUpLeg", nullptr, 0},
                   {"Spine", nullptr, 0}, {"LeftLeg", nullptr, 0}, {"RightLeg", nullptr, 0},
                   {"Spine", "Spine1", 0.7}, {"LeftFoot", nullptr, 0},
                   {"RightFoot", nullptr, 0}, {"Spine1", nullptr, 0},
                   {"LeftToeBase", nullptr, 0}, {"RightToeBase", nullptr, 0},
                   {"Neck1", nullptr, 0}, {"LeftShoulder", "LeftArm", 0.5},
                   {"RightShoulder", "RightArm", 0.5}, {"Head", nullptr, 0},
                   {"LeftArm", nullptr, 0}, {"RightArm", nullptr, 0},
                   {"LeftForeArm", nullptr, 0}, {"RightForeArm", nullptr, 0},
                   {"LeftHand", nullptr, 0}, {"RightHand", nullptr, 0}}}});
    Profile smpl{"smpl22", 1.0, {}};
    for (int j = 0; j < 22; ++j) smpl.joints[j] = {smpl22_bvh_names()[j], nullptr, 0};
    p.push_back(smpl);
    return p;
  }();
  return kProfiles;
}

// BVH joint names a profile needs that `m` lacks (deduplicated, table order).
std::vector<std::string> missing_joints(const Profile& p, const BvhMotion& m) {
  std::vector<std::string> missing;
  auto check = [&](const char* name) {
    if (name && m.find(name) < 0 &&
        std::find(missing.begin(), missing.end(), name) == missing.end())
      missing.push_back(name);
  };
  for (const Source& s : p.joints) check(s.a), check(s.b);
  return missing;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

BvhSkeletonMap map_bvh_skeleton(const BvhMotion& m) {
  const Profile* closest = nullptr;
  std::vector<std::string> closest_missing;
  for (const Profile& p : profiles()) {
    std::vector<std::string> missing = missing_joints(p, m);
    if (missing.empty()) {
      BvhSkeletonMap map{p.name, p.default_scale, {}};
      for (const Source& s : p.joints) {
        const int a = m.find(s.a);
        map.sources.push_back({a, s.b ? m.find(s.b) : a, s.b ? s.w : 0.0});
      }
      return map;
    }
    if (!closest || missing.size() < closest_missing.size()) {
      closest = &p;
      closest_missing = std::move(missing);
    }
  }
  std::vector<std::string> names;
  for (const Profile& p : profiles()) names.push_back(p.name);
  throw bad_input("unknown skeleton: cannot map it to the 22 SMPL joints; closest profile '" +
                  std::string(closest->name) + "' lacks joints: " + join(closest_missing))
      .file(m.path)
      .field("HIERARCHY")
      .hint("supported skeletons: " + join(names) +
            " (joint tables in dataprep/bvh/bvh_reader.h)");
}

}  // namespace mg
