#pragma once
// An 8-bit palette image and the few drawing primitives the renders need. Pixels are
// palette indices, so GIF frames need no colour quantisation and PNGs expand them.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

using Rgb = std::array<uint8_t, 3>;

// The fixed palette of every render (index -> colour).
enum PaletteIndex : uint8_t {
  kWhite = 0, kBlack, kGrey, kLightGrey, kRed, kBlue, kGreen, kOrange, kDarkGrey, kPaletteSize
};
const std::vector<Rgb>& render_palette();

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // (height, width) palette indices, row-major

  Image() = default;
  Image(int w, int h, uint8_t fill = kWhite) : width(w), height(h), pixels(size_t(w) * h, fill) {}
  void set(int x, int y, uint8_t c) {
    if (x >= 0 && y >= 0 && x < width && y < height) pixels[size_t(y) * width + x] = c;
  }
  uint8_t at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

// A line of the given thickness in pixels (round caps).
void draw_line(Image& img, double x0, double y0, double x1, double y1, uint8_t color,
               double thickness = 1.0);
void fill_circle(Image& img, double cx, double cy, double r, uint8_t color);
void fill_rect(Image& img, int x, int y, int w, int h, uint8_t color);
// ASCII text with a built-in 5x7 font, each font pixel drawn as scale x scale.
void draw_text(Image& img, int x, int y, const std::string& text, uint8_t color, int scale = 1);
int text_width(const std::string& text, int scale = 1);
// Copies `src` into `dst` with its top-left corner at (x, y).
void blit(Image& dst, const Image& src, int x, int y);

}  // namespace mg
