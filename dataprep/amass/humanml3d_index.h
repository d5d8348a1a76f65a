#pragma once
// HumanML3D's index.csv: which source file, which frames and which id each HumanML3D
// clip is (configs/humanml3d_amass/index.csv is the released copy), and the rules the
// upstream crop step applies to a row, quirks included (docs/motion-representation.md#the-index-rules):
//   - AMASS rows: the source's joints (at 20 fps after the stride) first lose a lead-in
//     chosen by substrings of the source path, applied one after the other: 60 frames
//     for Eyes_Japan_Dataset and for MPI_HDM05, 20 for TotalCapture and for MPI_Limits,
//     10 for Transitions_mocap; then frames [start_frame, end_frame) with Python slice
//     semantics (negative ends count from the end, everything clamped); then x -> -x;
//   - humanact12 rows (source path containing "humanact12") are taken whole and as they
//     are: no lead-in, no crop, no negation;
//   - every row also gives its mirror "M<id>".
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct IndexRow {
  std::string source_path;  // as written, e.g. ./pose_data/KIT/3/kick_high_left02_poses.npy
  int64_t start = 0, end = 0;
  std::string id;           // new_name without ".npy", e.g. 000000
  int64_t line = 0;         // 1-based line in the file, for messages
};

// Reads the header "source_path,start_frame,end_frame,new_name" and its rows. Throws
// mg::Error (BadInput) naming the file and line for another header, a row without 4
// fields, a frame that is not an integer, a new_name without ".npy" or seen twice.
std::vector<IndexRow> read_humanml3d_index(const std::string& path);

bool is_humanact12_row(const IndexRow& r);
// Frames dropped before the crop (0 for humanact12 rows).
int64_t index_lead_in(const IndexRow& r);

// [begin, end) of a source with `frames` frames that the row keeps (after the lead-in).
struct FrameRange {
  int64_t begin = 0, end = 0;
  int64_t length() const { return end - begin; }
};
FrameRange index_frames(const IndexRow& r, int64_t frames);

// The row's source path below upstream's pose_data/ folder ("KIT/3/kick_high_left02_poses.npy",
// "humanact12/humanact12/P01G01R01F0069T0143A0102.npy"); mg::Error naming the file and
// line when it does not start with "./pose_data/" or "pose_data/", or climbs with "..".
std::string index_relative_source(const IndexRow& r, const std::string& index_path);

}  // namespace mg
