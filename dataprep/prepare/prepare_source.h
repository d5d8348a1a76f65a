#pragma once
// The first half of `prepare`: a source (HumanML3D / KIT-ML folder, BVH folder, the
// synthetic generator) read into clips, before the length filter and extraction.
#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dataprep/motion/skeleton.h"
#include "dataprep/prepare/prepare_options.h"
#include "dataprep/prepare/raw_clip.h"
#include "dataprep/prepare/skip_log.h"

namespace mg {

struct PreparedSource {
  std::string dataset;                               // humanml3d | kit | bvh | amass | synthetic
  const Skeleton* skeleton = nullptr;                // extraction constants, fps
  std::vector<std::array<double, 3>> offsets;        // (J) target offsets for retargeting
  // Exactly one of the two is filled: raw joints to extract, or features taken as-is.
  std::vector<RawClip> raw;                          // (T, J, 3) positions, J = skeleton
  std::vector<FeatureClip> given;                    // (R, D) features
  std::map<std::string, std::vector<std::string>> splits;  // train/val/test -> clip ids
  SkipLog skipped;                                   // clips dropped while reading
  std::set<std::string> skipped_ids;                 // their ids (already counted)
};

// HumanML3D / KIT-ML layout under opts.root (see prepare.h for the rules).
PreparedSource load_layout_source(const PrepareOptions& opts);
// BVH folder (dataprep/bvh) and the synthetic generator (dataprep/synthetic).
PreparedSource load_bvh_source(const PrepareOptions& opts);
// AMASS sequences (dataprep/amass): by HumanML3D's index.csv, or a folder of .npz clips.
PreparedSource load_amass_source(const PrepareOptions& opts);
PreparedSource load_synthetic_source(const PrepareOptions& opts);

// Adds the mirror copy "M<id>" of every raw clip that has none, in its twin's splits
// (joints mirrored by dataprep/motion, captions by caption_mirror.h).
void add_mirror_copies(PreparedSource& src);

// Target offsets: from opts.target_file (first J rows of a (>= J, 3) .npy frame) or the
// HumanML3D built-in target; throws mg::Error for KIT without a target file.
std::vector<std::array<double, 3>> resolve_target_offsets(const PrepareOptions& opts,
                                                          const Skeleton& sk);

}  // namespace mg
