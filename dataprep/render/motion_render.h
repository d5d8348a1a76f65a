#pragma once
// Stick-figure renders of a joint sequence (T, J, 3), Y up: an animated GIF with a
// ground grid that follows the root, the root trajectory, the kinematic chains in
// colour (right limbs red, left limbs blue, spine black), the caption as title, and the
// pose-condition frames highlighted; plus a PNG strip of key frames.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/motion/skeleton.h"
#include "dataprep/render/image.h"

namespace mg {

// The colour of kinematic chain `chain` (HumanML3D / KIT order: right leg, left leg,
// spine, right arm, left arm): right limbs red, left limbs blue, spine black.
uint8_t chain_color(size_t chain);

struct RenderOptions {
  int width = 400, height = 400;    // pixels per frame
  double fps = 20;                  // playback rate of the GIF
  double view_radius = 1.6;         // half the visible extent, in joint units (m)
  double azimuth_deg = 35;          // camera yaw around +Y
  double elevation_deg = 20;        // camera tilt looking down
  std::string title;                // caption shown on top
  std::vector<int64_t> highlight;   // frames drawn as pose conditions (orange)
  int strip_frames = 8;             // key frames in the PNG strip
};

// One image per frame.
std::vector<Image> render_motion_frames(const float* joints, int64_t frames,
                                        const Skeleton& sk, const RenderOptions& opt);
// The key frames of the strip: evenly spaced, always including highlighted frames.
std::vector<int64_t> strip_frame_indices(int64_t frames, const RenderOptions& opt);
// Writes the GIF animation and the PNG strip (atomically).
void write_motion_gif(const std::string& path, const float* joints, int64_t frames,
                      const Skeleton& sk, const RenderOptions& opt);
void write_motion_strip(const std::string& path, const float* joints, int64_t frames,
                        const Skeleton& sk, const RenderOptions& opt);

}  // namespace mg
