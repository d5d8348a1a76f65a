// report.html: the page as a browser runs it (headless Chromium through
// tests/browser/check_report.py), the quantization it states, and captions as data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "core/base64.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/npy/npy.h"
#include "dataprep/render/chart.h"
#include "dataprep/render/html_report.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

const char kHostileCaption[] =
    "a person </script><script>window.__mg_xss=1</script> waves \"quoted\" 'twice' "
    "<img src=x onerror=\"window.__mg_xss=2\"> & <!-- bows -->";

// HumanML3D clip 012314 (joints and its features, read in place).
ReportFigure fixture_figure(const std::string& label) {
  const NpyArray j = read_npy(test::fixture("humanml3d/new_joints/012314.npy"));
  const NpyArray f = read_npy(test::fixture("humanml3d/new_joint_vecs/012314.npy"));
  ReportFigure fig;
  fig.label = label;
  fig.frames = f.shape[0];  // the features have one row less than the joints
  fig.joints.assign(j.data.begin(), j.data.begin() + fig.frames * 22 * 3);
  const std::vector<float> features(f.data.begin(), f.data.end());
  fig.contacts = contact_bits(features.data(), fig.frames, int(f.shape[1]));
  fig.condition_frames = {0, 1, 2, 3};
  return fig;
}

HtmlReport fixture_report() {
  HtmlReport r;
  r.title = "report <test>";
  r.subtitle = "motiongpt test";
  r.notes = {"notes are text: <b>not bold</b>"};
  r.skeleton = &humanml3d_skeleton();
  r.fps = 20;
  ReportSample s;
  s.name = "init_<x>";
  s.task = "init";
  s.caption = kHostileCaption;
  s.codes = {5, 9, 12};
  s.condition_code = {true, false, false};
  s.condition = {5};
  s.figures = {fixture_figure("generated"), fixture_figure("ground truth")};
  s.figures[1].condition_frames = {};
  r.samples.push_back(s);
  ReportSample bad = s;
  bad.name = "unparsed";
  bad.caption = "a person walks.";
  bad.parsed = false;
  bad.error = "unexpected character 'x' at 3 <b>";
  bad.figures.resize(1);
  r.samples.push_back(bad);
  r.tables = {{"Pose conditions", "a note", {"task", "Recon"}, {{"init", "6.330 ± 0.077"}, {"<key>", "5.9"}}}};
  Chart loss{"loss", "step", {{"loss", {1, 2, 3, 4}, {3, 2.5, 2, 1.8}}, {"val_loss", {2, 4}, {NAN, 2.1}}}};
  r.curves = {{"fine-tuning", {loss, Chart{"lr", "step", {{"lr", {1, 2, 3}, {1e-4, 3e-4, 2e-4}}}}}}};
  return r;
}

TEST(Base64, Rfc4648Vectors) {
  const std::pair<const char*, const char*> cases[] = {{"", ""},         {"f", "Zg=="},         {"fo", "Zm8="},
                                                       {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
                                                       {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : cases) EXPECT_EQ(base64_encode(in, std::strlen(in)), out) << in;
}

TEST(QuantizeJoints, ErrorIsWithinHalfAStepAndStated) {
  std::vector<float> joints;
  for (int i = 0; i < 3000; ++i) joints.push_back(float(std::sin(i * 0.37) * (1 + i % 3)));
  const QuantizedJoints q = quantize_joints(joints);
  double worst = 0;
  for (size_t i = 0; i < joints.size(); ++i) {
    const int c = int(i % 3);
    const double back = double(q.lo[c]) + double(q.q[i]) * double(q.step[c]);
    worst = std::max(worst, std::fabs(back - joints[i]));
    EXPECT_LE(std::fabs(back - joints[i]), 0.5 * q.step[c] * (1 + 1e-6) + 1e-9) << i;
  }
  EXPECT_DOUBLE_EQ(q.max_error, worst);
  EXPECT_GT(q.max_error, 0);
  // A constant axis is stored exactly.
  const QuantizedJoints flat = quantize_joints(std::vector<float>(30, 0.25f));
  EXPECT_EQ(flat.max_error, 0);
}

TEST(ContactBits, ReadTheFourContactChannels) {
  const int dim = 263;
  std::vector<float> f(2 * dim, 0.0f);
  f[259] = 1, f[262] = 1;            // frame 0: left heel, right toe
  f[dim + 260] = 1, f[dim + 261] = 0.6f;  // frame 1: left toe, right heel
  EXPECT_EQ(contact_bits(f.data(), 2, dim), (std::vector<uint8_t>{0b1001, 0b0110}));
}

TEST(ChartTicks, NiceStepsCoverTheRange) {
  EXPECT_EQ(chart_ticks(0, 1), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  const auto t = chart_ticks(1.83, 3.8);
  EXPECT_LE(t.front(), 1.83);
  EXPECT_GE(t.back(), 3.8);
  EXPECT_NEAR(t[1] - t[0], 0.5, 1e-12);
}

TEST(HtmlReport, DatasetTextCanNotCloseTheDataScript) {
  MG_REQUIRE_FIXTURES();
  const std::string page = html_report(fixture_report());
  EXPECT_EQ(test::count_of(page, "<script"), 2u);  // the data block and the page's script
  EXPECT_EQ(test::count_of(page, "</script>"), 2u);
  EXPECT_EQ(page.find("<img"), std::string::npos);
  EXPECT_NE(page.find("<title>report &lt;test&gt;</title>"), std::string::npos);
  EXPECT_EQ(page.find("http://"), page.find("http://www.w3.org/2000/svg"));  // the SVG namespace only
  EXPECT_EQ(page.find("https://"), std::string::npos);
}

// The browser checks: no console error or request, the player advances and
// seeks back to the same picture, joints read back within the stated error, and a
// hostile caption shown as text without running.
TEST(HtmlReport, ChromiumPlaysItShowsCaptionsAsTextAndGivesBackTheJoints) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  const HtmlReport r = fixture_report();
  write_html_report(dir / "report.html", r);
  const ReportFigure& fig = r.samples[0].figures[1];
  write_npy_f32(dir / "joints.npy", fig.joints.data(), {fig.frames, 22, 3});
  { std::ofstream(dir / "caption.txt", std::ios::binary) << kHostileCaption; }
  const auto res = test::check_report_in_browser(
      dir / "report.html", "--joints 0 1 '" + dir / "joints.npy" + "' --caption-file '" + dir / "caption.txt" + "'");
  EXPECT_EQ(res.exit_code, 0) << res.output;
  EXPECT_NE(res.output.find("report.html checks passed"), std::string::npos) << res.output;
}

// KIT-ML's 21-joint skeleton and 251-dim features play through the same page.
TEST(HtmlReport, AKitMotionPlays) {
  test::TempDir dir;
  const Skeleton& kit = kit_skeleton();
  ReportFigure fig;
  fig.label = "generated";
  fig.frames = 60;
  for (int64_t t = 0; t < fig.frames; ++t)
    for (int j = 0; j < kit.joints; ++j)
      fig.joints.insert(fig.joints.end(), {float(0.01 * t + 0.1 * std::sin(0.2 * t + j)), float(0.05 * j),
                                           float(0.1 * std::cos(0.3 * t + j))});
  std::vector<float> features(size_t(fig.frames) * kit.feature_dim, 0.0f);
  for (int64_t t = 0; t < fig.frames; t += 2) features[size_t(t * kit.feature_dim + kit.feature_dim - 1)] = 1;
  fig.contacts = contact_bits(features.data(), fig.frames, kit.feature_dim);
  EXPECT_EQ(fig.contacts[0], 0b1000);  // the right toe
  HtmlReport r;
  r.title = "kit";
  r.skeleton = &kit;
  r.fps = 12.5;
  r.samples.push_back({"kit_sample", "t2m", "a person walks.", true, "", {1, 2}, {false, false}, {}, {fig}});
  write_html_report(dir / "report.html", r);
  write_npy_f32(dir / "joints.npy", fig.joints.data(), {fig.frames, kit.joints, 3});
  const auto res = test::check_report_in_browser(dir / "report.html", "--joints 0 0 '" + dir / "joints.npy" + "'");
  EXPECT_EQ(res.exit_code, 0) << res.output;
}

// The checker itself fails on what it must catch: a page whose script throws.
TEST(HtmlReport, TheBrowserCheckFailsOnAScriptError) {
  test::TempDir dir;
  { std::ofstream(dir / "broken.html") << "<!DOCTYPE html><html><body><script>undefinedFunction();</script></body></html>"; }
  const auto res = test::check_report_in_browser(dir / "broken.html");
  EXPECT_NE(res.exit_code, 0) << res.output;
  EXPECT_NE(res.output.find("uncaught exception"), std::string::npos) << res.output;
}

}  // namespace
}  // namespace mg
