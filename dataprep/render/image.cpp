#include "dataprep/render/image.h"

#include <algorithm>
#include <cmath>

#include "dataprep/render/font5x7.h"

namespace mg {

const std::vector<Rgb>& render_palette() {
  static const std::vector<Rgb> p = {
      {255, 255, 255}, {20, 20, 20},  {150, 150, 150}, {225, 225, 225}, {215, 40, 40},
      {40, 80, 215},   {40, 160, 70}, {245, 150, 20},  {90, 90, 90}};
  return p;
}

void fill_circle(Image& img, double cx, double cy, double r, uint8_t color) {
  const int x0 = int(std::floor(cx - r)), x1 = int(std::ceil(cx + r));
  const int y0 = int(std::floor(cy - r)), y1 = int(std::ceil(cy + r));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) img.set(x, y, color);
}

void draw_line(Image& img, double x0, double y0, double x1, double y1, uint8_t color,
               double thickness) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, int(std::ceil(len * 2)));
  const double r = std::max(0.5, thickness / 2);
  for (int i = 0; i <= steps; ++i) {
    const double t = double(i) / steps;
    const double x = x0 + (x1 - x0) * t, y = y0 + (y1 - y0) * t;
    if (r <= 0.5) img.set(int(std::lround(x)), int(std::lround(y)), color);
    else fill_circle(img, x, y, r, color);
  }
}

void fill_rect(Image& img, int x, int y, int w, int h, uint8_t color) {
  for (int yy = std::max(0, y); yy < std::min(img.height, y + h); ++yy)
    for (int xx = std::max(0, x); xx < std::min(img.width, x + w); ++xx)
      img.pixels[size_t(yy) * img.width + xx] = color;
}

int text_width(const std::string& text, int scale) { return int(text.size()) * 6 * scale; }

void draw_text(Image& img, int x, int y, const std::string& text, uint8_t color, int scale) {
  for (size_t i = 0; i < text.size(); ++i) {
    const uint8_t* g = glyph5x7(text[i]);
    for (int col = 0; col < 5; ++col)
      for (int row = 0; row < 7; ++row)
        if (g[col] >> row & 1)
          fill_rect(img, x + int(i) * 6 * scale + col * scale, y + row * scale, scale, scale, color);
  }
}

void blit(Image& dst, const Image& src, int x, int y) {
  for (int yy = 0; yy < src.height; ++yy)
    for (int xx = 0; xx < src.width; ++xx) dst.set(x + xx, y + yy, src.at(xx, yy));
}

}  // namespace mg
