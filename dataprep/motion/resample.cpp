// Linear resampling of joint positions (resample.h).
#include "dataprep/motion/resample.h"

#include <algorithm>
#include <cmath>

namespace mg {

double snapped_frame_rate(double fps) {
  const double rounded = std::round(fps);
  return rounded > 0 && std::fabs(fps - rounded) <= 1e-3 * rounded ? rounded : fps;
}

std::vector<double> resample_positions(const std::vector<double>& positions, int64_t frames, int joints,
                                       double fps_in, double fps_out, int64_t* out_frames) {
  const int64_t width = int64_t(joints) * 3;
  const double duration = static_cast<double>(frames - 1) / fps_in;
  const int64_t T = static_cast<int64_t>(std::floor(duration * fps_out + 1e-9)) + 1;
  std::vector<double> out(static_cast<size_t>(T * width));
  for (int64_t k = 0; k < T; ++k) {
    const double s = static_cast<double>(k) * fps_in / fps_out;  // source frame position
    const int64_t i0 = std::min<int64_t>(static_cast<int64_t>(std::floor(s + 1e-9)), frames - 1);
    const int64_t i1 = std::min<int64_t>(i0 + 1, frames - 1);
    const double w = std::clamp(s - static_cast<double>(i0), 0.0, 1.0);
    for (int64_t c = 0; c < width; ++c)
      out[size_t(k * width + c)] = (1 - w) * positions[size_t(i0 * width + c)] + w * positions[size_t(i1 * width + c)];
  }
  *out_frames = T;
  return out;
}

}  // namespace mg
