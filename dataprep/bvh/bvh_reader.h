#pragma once
// BVH files -> mg::RawClip on the 22-joint HumanML3D/SMPL layout
// (docs/motion-representation.md#humanml3d-skeleton): parse, forward kinematics, joint map,
// units -> metres, resample to 20 fps, captions.
//
// Joint map. A BVH skeleton is recognised by one of three profiles; the first whose joints
// are all present is used. "lerp(A, B, w)" is the point (1-w)*A + w*B: it is used where
// the BVH has two joints at one place (CMU's zero offsets) or none where SMPL has one, so
// that no mapped bone has zero length (a zero bone makes the features NaN,
// docs/motion-representation.md#failure-cases).
//
// | j  | SMPL       | cmu_max (cgspeed 3dsMax: fixtures) | cmu_mb (cgspeed MotionBuilder) | smpl22 (bvh_writer.h) |
// |----|------------|-------------------------------------|--------------------------------|----------------------|
// | 0  | pelvis     | Hips                                | Hips                           | Pelvis     |
// | 1  | L_hip      | LeftHip                             | LeftUpLeg                      | L_Hip      |
// | 2  | R_hip      | RightHip                            | RightUpLeg                     | R_Hip      |
// | 3  | spine1     | Chest                               | Spine                          | Spine1     |
// | 4  | L_knee     | LeftKnee                            | LeftLeg                        | L_Knee     |
// | 5  | R_knee     | RightKnee                           | RightLeg                       | R_Knee     |
// | 6  | spine2     | lerp(Chest, Chest2, 0.7)            | lerp(Spine, Spine1, 0.7)       | Spine2     |
// | 7  | L_ankle    | LeftAnkle                           | LeftFoot                       | L_Ankle    |
// | 8  | R_ankle    | RightAnkle                          | RightFoot                      | R_Ankle    |
// | 9  | spine3     | Chest2                              | Spine1                         | Spine3     |
// | 10 | L_foot     | LeftToe                             | LeftToeBase                    | L_Foot     |
// | 11 | R_foot     | RightToe                            | RightToeBase                   | R_Foot     |
// | 12 | neck       | Neck                                | Neck1                          | Neck       |
// | 13 | L_collar   | lerp(LeftCollar, LeftShoulder, 0.5) | lerp(LeftShoulder, LeftArm, 0.5) | L_Collar |
// | 14 | R_collar   | lerp(RightCollar, RightShoulder, 0.5) | lerp(RightShoulder, RightArm, 0.5) | R_Collar |
// | 15 | head       | Head                                | Head                           | Head       |
// | 16 | L_shoulder | LeftShoulder                        | LeftArm                        | L_Shoulder |
// | 17 | R_shoulder | RightShoulder                       | RightArm                       | R_Shoulder |
// | 18 | L_elbow    | LeftElbow                           | LeftForeArm                    | L_Elbow    |
// | 19 | R_elbow    | RightElbow                          | RightForeArm                   | R_Elbow    |
// | 20 | L_wrist    | LeftWrist                           | LeftHand                       | L_Wrist    |
// | 21 | R_wrist    | RightWrist                          | RightHand                      | R_Wrist    |
//
// The 0.7 of spine2 follows the SMPL spacing spine1->spine2->spine3 (0.143 : 0.057 m).
// Hands, fingers, thumbs, CMU's LHipJoint/lowerback/lowerneck and end sites are unused.
// Feature extraction retargets every bone to the target length by its direction
// (docs/motion-representation.md#retargeting), so the map only has to get directions right;
// positions keep the BVH's own lengths.
//
// Units: metres = BVH units * scale; BvhOptions.scale = 0 picks the profile's default
// (CMU: 0.056444 m/unit, the ASF scale (1/0.45)*2.54/100; smpl22: 1, metres). Axes: BVH
// is Y-up by convention, as are the CMU files; positions are taken as they are (no
// flooring or re-centring: `prepare` does that, docs/motion-representation.md#floor-and-origin).
//
// Resampling to 20 fps (dataprep/motion/resample.h): output frame k is at time k/20 s,
// k = 0 .. floor(duration*20) with duration = (F-1)*frame_time; its positions are the
// linear interpolation of the FK positions of the two neighbouring source frames. A
// frame time within 0.1% of 1/n for an integer n (CMU's 0.0083333 -> 1/120) is taken as
// exactly 1/n, so 120 -> 20 fps picks every 6th source frame with no interpolation.
#include <map>
#include <string>
#include <vector>

#include "dataprep/bvh/bvh_file.h"
#include "dataprep/prepare/prepare_options.h"
#include "dataprep/prepare/raw_clip.h"

namespace mg {

// Default metres per unit of the CMU BVH conversions.
constexpr double kCmuBvhScale = 0.056444;

// Indices of BvhMotion::joints combined into one SMPL joint: (1-w)*a + w*b (b = a, w = 0
// for a plain joint).
struct BvhJointSource {
  int a = 0, b = 0;
  double w = 0;
};

struct BvhSkeletonMap {
  std::string profile;                  // "cmu_max" | "cmu_mb" | "smpl22"
  double default_scale = 1;             // metres per unit when BvhOptions.scale == 0
  std::vector<BvhJointSource> sources;  // (22) per SMPL joint
};

// Finds the profile that fits `m`. Throws mg::Error (BadInput) naming the file and the
// joints missing for the closest profile when none fits (an unknown skeleton).
BvhSkeletonMap map_bvh_skeleton(const BvhMotion& m);

// (T, 22, 3) SMPL-layout positions in metres at 20 fps from a parsed BVH (see above).
// `scale` = 0 means the profile default. Returns the number of frames in `frames`.
std::vector<double> bvh_to_smpl22(const BvhMotion& m, double scale, int64_t* frames);

// One BVH file -> RawClip (id = file stem, 22 joints, metres, 20 fps, no captions).
RawClip read_bvh_clip(const std::string& path, double scale = 0);

// Every *.bvh in opts.dir (sorted by name) -> RawClips with the captions of opts.captions
// (if set). A clip without caption lines gets no captions (prepare decides: skip with a
// counted warning, as HumanML3D does). Throws mg::Error for an empty or missing folder, a
// malformed file, an unknown skeleton, or a caption stem with no BVH file.
std::vector<RawClip> read_bvh_dir(const BvhOptions& opts);

// The files read_bvh_dir reads (sorted *.bvh, then the captions file if set).
std::vector<std::string> bvh_input_files(const BvhOptions& opts);

}  // namespace mg
