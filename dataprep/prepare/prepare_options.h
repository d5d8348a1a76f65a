#pragma once
// `data:` — options of the `prepare` stage (dataset source -> motions.h5).
#include <string>

namespace mg {

struct SyntheticOptions {
  int clips_per_family = 24;   // clips for each action family (walk, run, jump, ...)
  int seed = 7;                // the generator's own seed (the dataset is deterministic)
  double val_fraction = 0.1;   // share of clips in val, and in test
  // Share of clips that start in a random uncaptioned idle pose blending into the action,
  // and (drawn apart) that end blending into one: the text then does not tell the first
  // and last poses, so pose conditions carry information (0 = actions only).
  double framing = 0.75;
  // Copies of every train clip with the same captions and other framing draws (ids
  // "<family>_<index>" then "<family>_<index>_f<k>"); val and test clips have none. Copy
  // k's lead-in is draw (k+1)/2 and its tail draw k/2, so each copy has a twin that
  // differs in one end only: teacher-forced, nothing but the condition then tells that
  // end, and a model that memorises training sequences has to read it.
  int framings = 1;
};

struct BvhOptions {
  std::string dir;             // folder of *.bvh files
  std::string captions;        // side file: one line per clip "<file stem>#<caption>"
  double scale = 0.0;          // metres per BVH unit; 0 = CMU default (0.056444)
};

// AMASS SMPL+H G sequences (docs/motion-representation.md#from-amass-to-joints).
struct AmassOptions {
  std::string dir;             // AMASS root: <dataset>/<subject>/<name>_poses.npz
  std::string index;           // HumanML3D index.csv (configs/humanml3d_amass/index.csv):
                               // its rows, ids and crops, captions and splits from data.root;
                               // empty: every *.npz under dir is one clip
  std::string humanact12;      // folder of HumanAct12 joint .npy files (index rows humanact12/...)
  std::string male_model;      // SMPL-H model.npz per gender (the user's files)
  std::string female_model;
  std::string neutral_model;   // optional: neutral sequences use the female model without it
  std::string captions;        // without index: "<clip id>#<caption>" side file
  // stride: every int(fps / 20)-th frame, as upstream (a rate that is not a multiple of
  // 20 then plays faster); interpolate: positions at k / 20 s, linearly interpolated
  // (the user's own captures at 50 or 59.94 fps; not with index, whose frame numbers
  // count strided frames)
  std::string resample = "stride";
};

struct PrepareOptions {
  std::string source = "synthetic";  // humanml3d | kit | bvh | amass | synthetic
  std::string root;                  // dataset folder (humanml3d / kit layouts)
  std::string input = "joints";      // joints (raw positions, extracted here) | features
  bool mirror = false;               // make `M` ids from joints when the files lack them
  std::string annotations;           // kit: TMR annotations JSON instead of texts/ (optional)
  std::string target_file;           // .npy target frame (>= J, 3) for retargeting; empty =
                                     // HumanML3D's 000021 frame 0 (kit joints need one)
  int threads = 2;                   // extraction threads (0 = all hardware threads)
  int min_len = 0;                   // minimum feature rows (0 = dataset default: 40 / 24)
  int max_len = 200;                 // clips must have fewer rows than this
  std::string stats = "dataset";     // dataset (Mean/Std of HumanML3D) | meta (evaluator /25)
  std::string mean_file;             // optional: load Mean/Std instead of computing them
  std::string std_file;
  std::string output = "motions.h5"; // relative to run.work_dir
  SyntheticOptions synthetic;
  BvhOptions bvh;
  AmassOptions amass;
};

}  // namespace mg
