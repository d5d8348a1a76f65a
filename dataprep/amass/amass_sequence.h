#pragma once
// One AMASS sequence (`*_poses.npz`, SMPL+H G) and its joint positions as HumanML3D's
// raw step computes them (docs/motion-representation.md#from-amass-to-joints):
//   frames 0, s, 2s, ... with s = int(mocap_framerate / 20) (a rate that is not a
//   multiple of 20 is played faster, as upstream does; counted by the caller);
//   joints = FK of the 52 SMPL-H joints of the gender's body model shaped by the first
//   10 betas, plus trans; axes (x, y, z) -> (x, z, y), the layout of upstream's
//   pose_data/ files (the x negation that makes it a rotation is the caller's step).
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/amass/body_model.h"

namespace mg {

struct AmassSequence {
  std::string path;
  double fps = 0;              // mocap_framerate (or mocap_frame_rate)
  int64_t frames = 0;          // T
  std::vector<double> poses;   // (T, 156) axis-angle: root, 21 body joints, 30 hand joints
  std::vector<double> trans;   // (T, 3) metres
  std::vector<double> betas;   // shape coefficients (the first 10 are used)
  std::string gender;          // male | female | neutral
};

// Reads and checks `path` (members poses, trans, betas, gender, mocap_framerate).
// Throws mg::Error (BadInput) naming "file.npz:member.npy" for a missing member, a wrong
// dtype or shape (a SMPL-X sequence's 165 pose values included), NaN/Inf, an unknown
// gender, or a frame rate below 20.
AmassSequence read_amass_sequence(const std::string& path);
// The same into `s`, reusing its buffers: a reader of many files keeps one per thread
// and spares the page faults of fresh memory, which cost more than the reading.
void read_amass_sequence(const std::string& path, AmassSequence& s);

// The subsampling stride int(fps / 20) (>= 1 for a sequence read_amass_sequence accepts).
int64_t amass_frame_step(const AmassSequence& s);

// (T', joints, 3) positions of the model's first `joints` joints (52: all; 22: the body
// joints HumanML3D's features use) in upstream pose_data axes at frames 0, step, 2 step,
// ... (T' = ceil(T / step); step 0 = amass_frame_step), computed on `threads` threads.
std::vector<double> amass_joints(const AmassSequence& s, const BodyModel& m, int joints, int threads,
                                 int64_t* out_frames, int64_t step = 0);

}  // namespace mg
