#pragma once
// The `prepare` stage: a dataset source (HumanML3D / KIT-ML layout, BVH files, or the
// synthetic generator) -> motions.h5 (features, ids, captions, splits, Mean/Std).
//
// Sources (data.source):
//   humanml3d / kit  folder data.root in the HumanML3D layout (prepare_source.h /
//                    layout_source.cpp): the clips are the ids of train/val/test.txt;
//                    input joints -> joints/<id>.npy extracted here (HumanML3D (T,22|24|52,3),
//                    first 22 used; KIT (T,21,3) with data.target_file); input features ->
//                    new_joint_vecs/<id>.npy as-is (<f4 or <f8). Captions from texts/<id>.txt
//                    or data.annotations (TMR KIT JSON).
//   bvh              every *.bvh of data.bvh.dir (dataprep/bvh), captions from
//                    data.bvh.captions; splits from train/val/test.txt in that folder if
//                    present, else all train.
//   synthetic        dataprep/synthetic with data.synthetic.*.
// data.mirror (joints only): every base id gets its `M` twin (same split), mirrored from
// the joints when the M file is absent; captions from texts/M<id>.txt or the base's,
// mirrored (caption_mirror.h).
// Counted warnings (clip or caption dropped, the loaders' convention): split id without
// a motion file, clip outside min_len <= R < max_len, NaN/Inf values, no captions,
// segment caption outside the length filter. Everything else that is wrong is fatal
// (mg::Error, exit 2), and no motions.h5 is written.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/prepare/prepare_options.h"

namespace mg {

struct PrepareReport {
  int64_t clips = 0;          // clips written
  int64_t frames = 0;         // feature rows written
  int64_t skipped = 0;        // clips skipped with a counted warning
  std::vector<std::string> warnings;  // one line per skip reason (counted)
  int64_t dropped_captions = 0;       // segment captions outside the length filter
  int64_t extracted_frames = 0;       // joint frames run through extraction (0 for features)
  double read_seconds = 0, extract_seconds = 0, write_seconds = 0;  // phase timings
};

// Reads the source described by `opts`, writes `output_path` atomically (never a file
// that looks complete on failure). Throws mg::Error (exit 2) on fatal bad input.
// `config_yaml` (the resolved config) is stored in the file's `config` attribute.
PrepareReport run_prepare(const PrepareOptions& opts, const std::string& output_path);
PrepareReport run_prepare(const PrepareOptions& opts, const std::string& output_path,
                          const std::string& config_yaml);

// The files `prepare` reads for `opts` (for the stage runner's stamp); folders are
// listed as folders and hashed by their listing.
std::vector<std::string> prepare_inputs(const PrepareOptions& opts);

// Throws mg::Error (exit 2) naming the config key for option combinations that cannot
// work (mirror with features input, mean_file without std_file, missing root, ...).
void check_prepare_options(const PrepareOptions& opts);

}  // namespace mg
