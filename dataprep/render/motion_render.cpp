#include "dataprep/render/motion_render.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "dataprep/render/gif_writer.h"
#include "dataprep/render/png_writer.h"

namespace mg {

uint8_t chain_color(size_t chain) {
  static const uint8_t colors[] = {kRed, kBlue, kBlack, kRed, kBlue};
  return colors[chain % 5];
}

namespace {

// Orthographic camera that follows the root on the ground plane.
struct Camera {
  double ca, sa, ce, se, scale, cx, cy, fx, fz;
  Camera(const RenderOptions& o, double follow_x, double follow_z, int w, int h) {
    const double a = o.azimuth_deg * M_PI / 180, e = o.elevation_deg * M_PI / 180;
    ca = std::cos(a); sa = std::sin(a); ce = std::cos(e); se = std::sin(e);
    scale = std::min(w, h) / (2.0 * o.view_radius);
    cx = w / 2.0;
    cy = h * 0.62;
    fx = follow_x;
    fz = follow_z;
  }
  void project(double x, double y, double z, double& sx, double& sy) const {
    x -= fx;
    z -= fz;
    const double xr = x * ca - z * sa, zr = x * sa + z * ca;
    sx = cx + xr * scale;
    sy = cy - (y * ce - zr * se) * scale;
  }
};

void draw_ground(Image& img, const Camera& cam, double radius) {
  const double step = 0.5, ext = radius * 1.6;
  const double x0 = std::floor((cam.fx - ext) / step) * step, z0 = std::floor((cam.fz - ext) / step) * step;
  for (double g = 0; g <= 2 * ext + step; g += step) {
    double ax, ay, bx, by;
    cam.project(x0 + g, 0, z0, ax, ay);
    cam.project(x0 + g, 0, z0 + 2 * ext + step, bx, by);
    draw_line(img, ax, ay, bx, by, kLightGrey, 1);
    cam.project(x0, 0, z0 + g, ax, ay);
    cam.project(x0 + 2 * ext + step, 0, z0 + g, bx, by);
    draw_line(img, ax, ay, bx, by, kLightGrey, 1);
  }
}

std::vector<std::string> wrap(const std::string& text, size_t width) {
  std::vector<std::string> lines;
  std::string line;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t sp = text.find(' ', pos);
    std::string word = text.substr(pos, sp == std::string::npos ? std::string::npos : sp - pos);
    pos = sp == std::string::npos ? text.size() : sp + 1;
    if (!line.empty() && line.size() + 1 + word.size() > width) { lines.push_back(line); line.clear(); }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

Image render_one(const float* joints, int64_t frames, int64_t t, const Skeleton& sk,
                 const RenderOptions& o, int w, int h, bool with_title) {
  const int J = sk.joints;
  const float* f = joints + t * J * 3;
  Image img(w, h, kWhite);
  Camera cam(o, f[0], f[2], w, h);
  draw_ground(img, cam, o.view_radius);
  for (int64_t s = 1; s < frames; ++s) {  // root trajectory on the ground
    double ax, ay, bx, by;
    const float* p = joints + (s - 1) * J * 3;
    const float* q = joints + s * J * 3;
    cam.project(p[0], 0, p[2], ax, ay);
    cam.project(q[0], 0, q[2], bx, by);
    draw_line(img, ax, ay, bx, by, s <= t ? kBlue : kGrey, 1.5);
  }
  const bool cond = std::find(o.highlight.begin(), o.highlight.end(), t) != o.highlight.end();
  const double thick = std::max(2.0, w / 110.0);
  for (size_t c = 0; c < sk.chains.size(); ++c) {
    const auto& chain = sk.chains[c];
    for (size_t k = 0; k + 1 < chain.size(); ++k) {
      const float* a = f + chain[k] * 3;
      const float* b = f + chain[k + 1] * 3;
      double ax, ay, bx, by;
      cam.project(a[0], a[1], a[2], ax, ay);
      cam.project(b[0], b[1], b[2], bx, by);
      draw_line(img, ax, ay, bx, by, cond ? uint8_t(kOrange) : chain_color(c), thick);
    }
  }
  if (cond) {
    for (int i = 0; i < 3; ++i) {
      fill_rect(img, i, 0, 1, h, kOrange); fill_rect(img, w - 1 - i, 0, 1, h, kOrange);
      fill_rect(img, 0, i, w, 1, kOrange); fill_rect(img, 0, h - 1 - i, w, 1, kOrange);
    }
    draw_text(img, w - text_width("pose condition") - 8, with_title ? 44 : 8, "pose condition", kOrange);
  }
  if (with_title) {
    const int scale = w >= 320 ? 2 : 1;  // small frames get the small font
    int y = 6;
    for (const auto& line : wrap(o.title, size_t(std::max(8, (w - 12) / (6 * scale)))))
      { draw_text(img, 6, y, line, kBlack, scale); y += 9 * scale; }
  }
  draw_text(img, 6, h - 14, "frame " + std::to_string(t + 1) + "/" + std::to_string(frames), kDarkGrey);
  return img;
}

void check_input(int64_t frames, const Skeleton& sk) {
  if (frames <= 0) throw bad_input("render: motion has no frames");
  if (sk.chains.empty()) throw internal_error("render: skeleton without chains");
}

}  // namespace

std::vector<Image> render_motion_frames(const float* joints, int64_t frames, const Skeleton& sk,
                                        const RenderOptions& opt) {
  check_input(frames, sk);
  std::vector<Image> out;
  out.reserve(size_t(frames));
  for (int64_t t = 0; t < frames; ++t)
    out.push_back(render_one(joints, frames, t, sk, opt, opt.width, opt.height, true));
  return out;
}

std::vector<int64_t> strip_frame_indices(int64_t frames, const RenderOptions& opt) {
  std::vector<int64_t> idx;
  const int n = int(std::max<int64_t>(1, std::min<int64_t>(opt.strip_frames, frames)));
  for (int i = 0; i < n; ++i) idx.push_back(n == 1 ? 0 : int64_t(std::llround(double(i) * (frames - 1) / (n - 1))));
  for (int64_t h : opt.highlight)
    if (h >= 0 && h < frames) {
      auto nearest = std::min_element(idx.begin(), idx.end(), [h](int64_t a, int64_t b) {
        return std::llabs(a - h) < std::llabs(b - h);
      });
      *nearest = h;  // show the condition frame itself
    }
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return idx;
}

void write_motion_gif(const std::string& path, const float* joints, int64_t frames,
                      const Skeleton& sk, const RenderOptions& opt) {
  const int delay = std::max(2, int(std::lround(100.0 / opt.fps)));
  write_gif(path, render_motion_frames(joints, frames, sk, opt), delay);
}

void write_motion_strip(const std::string& path, const float* joints, int64_t frames,
                        const Skeleton& sk, const RenderOptions& opt) {
  check_input(frames, sk);
  const auto idx = strip_frame_indices(frames, opt);
  const int cell = std::max(160, opt.width / 2), title_h = 30;
  Image strip(cell * int(idx.size()), cell + title_h, kWhite);
  draw_text(strip, 6, 8, opt.title, kBlack, 2);
  for (size_t i = 0; i < idx.size(); ++i) {
    Image one = render_one(joints, frames, idx[i], sk, opt, cell, cell, false);
    blit(strip, one, int(i) * cell, title_h);
    fill_rect(strip, int(i) * cell, title_h, 1, cell, kGrey);
  }
  write_png(path, strip);
}

}  // namespace mg
