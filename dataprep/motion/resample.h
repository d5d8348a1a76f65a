#pragma once
// Joint positions from a capture rate to another by linear interpolation (BVH files,
// AMASS captures with data.amass.resample: interpolate): output frame k is at time
// k / fps_out, k = 0 .. floor(duration * fps_out) with duration = (F - 1) / fps_in, and
// holds the interpolation of the two source frames around it. (Interpolating positions
// rather than angles shortens bones slightly between frames; at mocap rates the effect
// is below 1 mm.)
#include <cstdint>
#include <vector>

namespace mg {

// `fps` snapped to the nearest integer when within 0.1% of it (CMU BVH writes 0.0083333
// for 1/120 s; 119.88 stays), so integer ratios pick source frames exactly.
double snapped_frame_rate(double fps);

// (F, J, 3) at fps_in -> (T, J, 3) at fps_out; *out_frames = T.
std::vector<double> resample_positions(const std::vector<double>& positions, int64_t frames, int joints,
                                       double fps_in, double fps_out, int64_t* out_frames);

}  // namespace mg
