#pragma once
// Mirroring of raw joints (docs/motion-representation.md#mirroring), done before extraction: negate
// x of every joint, then swap the left/right joint indices. Features of the mirror are
// made by re-running the extraction (there is no exact feature-space mirror).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

// Left/right pairs for raw arrays of `joints` joints per frame:
//   21 -> KIT-ML MMM pairs (LS/RS, LE/RE, LW/RW, LH/RH, LK/RK, LA/RA, LMrot/RMrot, LF/RF),
//         by name: the KIT mirroring code itself is not public;
//   22 or 24 -> the 8 SMPL body pairs (1-2, 4-5, 7-8, 10-11, 13-14, 16-17, 18-19, 20-21);
//   52 -> body pairs plus the SMPL-H hands paired finger k with finger k (22+i <-> 37+i).
// Throws mg::Error (BadInput) for any other joint count.
std::vector<std::array<int, 2>> mirror_pairs_for(int joints);

// In place on (frames, joints, 3) row-major positions.
void mirror_joints(double* positions, int64_t frames, int joints);
std::vector<double> mirrored_joints(const std::vector<double>& positions, int64_t frames,
                                    int joints);

// "M" + id: the id of a mirror copy (HumanML3D / KIT-ML convention).
std::string mirrored_id(const std::string& id);

}  // namespace mg
