// Renders are checked by an independent decoder (Pillow, Debian's python3-pil): the GIF
// decodes to exactly the frames we drew, the PNG to the strip image.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/npy/npy.h"
#include "dataprep/render/gif_writer.h"
#include "dataprep/render/motion_render.h"
#include "dataprep/render/png_writer.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

// A noisy image exercises LZW table growth, code-size steps and table resets.
Image noise_image(int w, int h, uint32_t seed) {
  Image img(w, h);
  for (auto& p : img.pixels) {
    seed = seed * 1664525u + 1013904223u;
    p = uint8_t((seed >> 24) % kPaletteSize);
  }
  return img;
}

std::string pixel_list(const Image& img) {
  std::string s = "[";
  for (size_t i = 0; i < img.pixels.size(); ++i) s += (i ? "," : "") + std::to_string(img.pixels[i]);
  return s + "]";
}

// Pillow decodes later GIF frames to RGB, so compare colours through the palette.
std::string palette_list() {
  std::string s = "[";
  for (const Rgb& c : render_palette())
    s += "(" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) + "),";
  return s + "]";
}

TEST(Gif, PillowDecodesExactPixels) {
  MG_REQUIRE_PYTHON("PIL");
  test::TempDir dir;
  std::vector<Image> frames = {noise_image(97, 61, 1), Image(97, 61, kBlue), noise_image(97, 61, 2)};
  draw_text(frames[1], 3, 3, "Hello, motion 123", kWhite, 2);
  write_gif(dir / "a.gif", frames, 5);
  std::string code = "from PIL import Image\nim = Image.open('" + dir / "a.gif" + "')\n"
                     "assert im.size == (97, 61), im.size\nassert im.n_frames == 3, im.n_frames\n"
                     "expected = [" + pixel_list(frames[0]) + "," + pixel_list(frames[1]) + "," +
                     pixel_list(frames[2]) + "]\n"
                     "pal = " + palette_list() + "\n"
                     "for i in range(3):\n  im.seek(i)\n"
                     "  assert list(im.convert('RGB').getdata()) == [pal[p] for p in expected[i]], i\n"
                     "  assert im.info['duration'] == 50, im.info\nprint('ok')\n";
  auto r = test::run_python(code);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(Png, PillowDecodesExactPixels) {
  MG_REQUIRE_PYTHON("PIL");
  test::TempDir dir;
  Image img = noise_image(50, 31, 9);
  write_png(dir / "a.png", img);
  auto r = test::run_python("from PIL import Image\nim = Image.open('" + dir / "a.png" +
                            "')\nassert im.size == (50, 31)\nassert list(im.getdata()) == " +
                            pixel_list(img) + "\nprint('ok')\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(MotionRender, RealClipRendersGifAndStrip) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("PIL");
  test::TempDir dir;
  std::vector<int64_t> shape;
  std::vector<float> joints = read_npy_f32(test::fixture("humanml3d/new_joints/012314.npy"), &shape);
  ASSERT_EQ(shape.size(), 3u);
  RenderOptions opt;
  opt.width = opt.height = 160;
  opt.title = "a person serves a tennis ball";
  opt.highlight = {0, 1, 2, 3};
  const int64_t frames = 40;
  write_motion_gif(dir / "m.gif", joints.data(), frames, humanml3d_skeleton(), opt);
  write_motion_strip(dir / "m.png", joints.data(), shape[0], humanml3d_skeleton(), opt);
  auto r = test::run_python(
      "from PIL import Image\nim = Image.open('" + dir / "m.gif" + "')\n"
      "assert im.n_frames == 40 and im.size == (160, 160)\n"
      "im.seek(0); f0 = im.convert('RGB'); im.seek(20); f20 = im.convert('RGB')\n"
      "orange = sum(1 for p in f0.getdata() if p == (245, 150, 20))\n"
      "red = sum(1 for p in f20.getdata() if p == (215, 40, 40))\n"
      "blue = sum(1 for p in f20.getdata() if p == (40, 80, 215))\n"
      "assert orange > 100, orange\nassert red > 50 and blue > 50, (red, blue)\n"
      "s = Image.open('" + dir / "m.png" + "')\nassert s.size == (8 * 160, 190), s.size\nprint('ok')\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(MotionRender, StripIncludesConditionFrames) {
  RenderOptions opt;
  opt.strip_frames = 4;
  opt.highlight = {5};
  auto idx = strip_frame_indices(100, opt);
  EXPECT_NE(std::find(idx.begin(), idx.end(), 5), idx.end());
  EXPECT_EQ(idx.front(), 5);  // replaced the nearest evenly spaced frame (0)
  EXPECT_EQ(idx.back(), 99);
  EXPECT_THROW(render_motion_frames(nullptr, 0, humanml3d_skeleton(), opt), Error);
}

}  // namespace
}  // namespace mg
