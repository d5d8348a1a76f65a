#pragma once
// BVH (Biovision hierarchy) files: the parsed hierarchy and motion table, the parser, and
// forward kinematics to global joint positions in BVH units.
//
// Accepted syntax (what mocap exporters write, the CMU cgspeed conversion included):
// keywords HIERARCHY, ROOT, JOINT, End Site, OFFSET, CHANNELS, MOTION, "Frames:",
// "Frame Time:"; any whitespace (tabs, no indentation, CRLF and LF mixed); the root and
// joints may have 3 or 6 channels in any order of X/Y/Z position/rotation. A frame line
// holds exactly `channels` numbers. Anything else is an mg::Error (BadInput) that names
// the file and the 1-based line: missing HIERARCHY or MOTION, a bad channel count, an
// unknown channel name, unbalanced braces, a wrong number of values in a frame line, a
// non-numeric value, or a Frames count that disagrees with the frame lines.
//
// Rotation convention (the BVH standard): a joint's local rotation is the product of its
// rotation channels in the order they are listed, R = R(c1) * R(c2) * R(c3), angles in
// degrees; global position of joint j = global position of its parent +
// global rotation of the parent * (offset[j] + position channels of j, if any).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
  std::string name;
  int parent = -1;                      // index into BvhMotion::joints, -1 for the root
  std::array<double, 3> offset{};       // BVH units, in the parent's frame
  std::vector<BvhChannel> channels;     // 0, 3 or 6 channels, file order
  int first_channel = 0;                // column of channels[0] in a frame row
  int line = 0;                         // 1-based line of the ROOT/JOINT keyword
};

struct BvhEndSite {
  int parent = -1;                      // joint the end site hangs from
  std::array<double, 3> offset{};       // BVH units
};

struct BvhMotion {
  std::string path;                     // for error messages
  std::vector<BvhJoint> joints;         // depth-first file order (end sites excluded)
  std::vector<BvhEndSite> end_sites;
  int channels = 0;                     // C: values per frame line
  int64_t frames = 0;                   // F
  double frame_time = 0;                // seconds per frame, as written in the file
  std::vector<double> values;           // (F, C) row-major, file units and degrees

  // Index of the joint named `name`, or -1.
  int find(const std::string& name) const;
};

// Parses BVH text; `path` only labels errors. Throws mg::Error (BadInput).
BvhMotion parse_bvh(const std::string& text, const std::string& path);
// Reads and parses a file. Throws mg::Error (BadInput) when unreadable or malformed.
BvhMotion read_bvh(const std::string& path);

// Forward kinematics of every frame: (F, J, 3) global joint positions in BVH units,
// J = joints.size() (end sites excluded).
std::vector<double> bvh_global_positions(const BvhMotion& m);

}  // namespace mg
