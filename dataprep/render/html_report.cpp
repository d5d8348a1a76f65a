#include "dataprep/render/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/atomic_file.h"
#include "core/base64.h"
#include "core/error.h"
#include "core/json.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/render/motion_render.h"
#include "dataprep/render/report_assets.h"

namespace mg {
namespace {

std::string hex_color(uint8_t index) {
  const Rgb& c = render_palette()[index];
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

// Text inside an element of the page's own markup (the <title>).
std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

Json numbers_or_null(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(Json::number_or_null(x));
  return a;
}

Json figure_json(const ReportFigure& f, int joints, double& max_error) {
  if (f.joints.size() != size_t(f.frames) * joints * 3)
    throw internal_error("report figure '" + f.label + "': joints do not match frames x J x 3");
  const QuantizedJoints q = quantize_joints(f.joints);
  max_error = std::max(max_error, q.max_error);
  Json j = Json::object();
  j["label"] = f.label;
  j["frames"] = f.frames;
  Json lo = Json::array(), step = Json::array();
  for (int c = 0; c < 3; ++c) lo.push_back(double(q.lo[c])), step.push_back(double(q.step[c]));
  j["lo"] = lo;
  j["step"] = step;
  // Little-endian uint16, as the page's DataView reads them.
  std::string bytes(q.q.size() * 2, '\0');
  for (size_t i = 0; i < q.q.size(); ++i) bytes[2 * i] = char(q.q[i] & 0xff), bytes[2 * i + 1] = char(q.q[i] >> 8);
  j["joints"] = base64_encode(bytes.data(), bytes.size());
  j["contacts"] = f.contacts.empty() ? std::string() : base64_encode(f.contacts.data(), f.contacts.size());
  j["condition_frames"] = Json::array_of(f.condition_frames);
  return j;
}

Json report_json(const HtmlReport& r) {
  if (!r.skeleton) throw internal_error("html_report: no skeleton");
  const Skeleton& sk = *r.skeleton;
  Json j = Json::object();
  j["format"] = "motiongpt.report_page";
  j["version"] = 1;
  j["title"] = r.title;
  j["subtitle"] = r.subtitle;
  j["notes"] = Json::array_of(r.notes);
  j["fps"] = r.fps;
  Json skel = Json::object();
  skel["name"] = sk.name;
  skel["joints"] = sk.joints;
  Json chains = Json::array(), colors = Json::array();
  for (size_t c = 0; c < sk.chains.size(); ++c) {
    chains.push_back(Json::array_of(sk.chains[c]));
    colors.push_back(hex_color(chain_color(c)));
  }
  skel["chains"] = chains;
  skel["chain_colors"] = colors;
  skel["feet"] = Json::array_of(std::vector<int>{sk.foot_left[0], sk.foot_left[1], sk.foot_right[0], sk.foot_right[1]});
  j["skeleton"] = skel;
  Json tables = Json::array();
  for (const ReportTable& t : r.tables) {
    Json o = Json::object();
    o["title"] = t.title;
    o["note"] = t.note;
    o["header"] = Json::array_of(t.header);
    Json rows = Json::array();
    for (const auto& row : t.rows) rows.push_back(Json::array_of(row));
    o["rows"] = rows;
    tables.push_back(o);
  }
  j["tables"] = tables;
  Json curves = Json::array();
  for (const ChartGroup& g : r.curves) {
    Json o = Json::object(), charts = Json::array();
    o["title"] = g.title;
    for (const Chart& c : g.charts) {
      Json cj = Json::object(), series = Json::array();
      cj["title"] = c.title;
      cj["x_label"] = c.x_label;
      for (const ChartSeries& s : c.series) {
        Json sj = Json::object();
        sj["name"] = s.name;
        sj["x"] = numbers_or_null(s.x);
        sj["y"] = numbers_or_null(s.y);
        series.push_back(sj);
      }
      cj["series"] = series;
      charts.push_back(cj);
    }
    o["charts"] = charts;
    curves.push_back(o);
  }
  j["curves"] = curves;
  double max_error = 0;
  Json samples = Json::array();
  for (const ReportSample& s : r.samples) {
    Json o = Json::object();
    o["name"] = s.name;
    o["task"] = s.task;
    o["caption"] = s.caption;
    o["parsed"] = s.parsed;
    o["error"] = s.error;
    o["codes"] = Json::array_of(s.codes);
    Json marks = Json::array();
    for (size_t i = 0; i < s.codes.size(); ++i) marks.push_back(i < s.condition_code.size() && s.condition_code[i]);
    o["condition_code"] = marks;
    o["condition"] = Json::array_of(s.condition);
    Json figs = Json::array();
    for (const ReportFigure& f : s.figures) figs.push_back(figure_json(f, sk.joints, max_error));
    o["figures"] = figs;
    samples.push_back(o);
  }
  j["samples"] = samples;
  Json quant = Json::object();
  quant["bits"] = 16;
  quant["max_error_m"] = max_error;
  j["quantization"] = quant;
  return j;
}

// JSON inside <script type="application/json">: no '<' may appear, so no text of the
// data can close the element ("</script>") or open a comment ("<!--").
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

}  // namespace

QuantizedJoints quantize_joints(const std::vector<float>& joints) {
  QuantizedJoints q;
  const size_t n = joints.size() / 3;
  q.q.resize(joints.size());
  for (int c = 0; c < 3; ++c) {
    float lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; ++i) {
      const float v = joints[3 * i + c];
      if (!std::isfinite(v)) throw bad_input("joint position is not finite").field("joints");
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    if (n == 0) lo = hi = 0;
    q.lo[c] = lo;
    q.step[c] = hi > lo ? (hi - lo) / 65535.0f : 1.0f;
    for (size_t i = 0; i < n; ++i) {
      const double v = joints[3 * i + c];
      const double k = std::round((v - double(lo)) / double(q.step[c]));
      const uint16_t u = uint16_t(std::clamp(k, 0.0, 65535.0));
      q.q[3 * i + c] = u;
      // What the page computes: lo + q * step in double precision.
      q.max_error = std::max(q.max_error, std::fabs(double(lo) + double(u) * double(q.step[c]) - v));
    }
  }
  return q;
}

std::vector<uint8_t> contact_bits(const float* features, int64_t frames, int dim) {
  const FeatureLayout layout = FeatureLayout::for_dim(dim);
  std::vector<uint8_t> bits(size_t(frames), 0);
  for (int64_t f = 0; f < frames; ++f)
    for (int k = 0; k < 4; ++k)
      if (features[f * dim + layout.contacts + k] > 0.5f) bits[size_t(f)] |= uint8_t(1 << k);
  return bits;
}

std::string html_report(const HtmlReport& r) {
  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  // Nothing may be fetched: no network, no file next to the page.
  page += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
          "style-src 'unsafe-inline'; img-src data:\">\n";
  page += "<title>" + html_escape(r.title) + "</title>\n<style>\n" + std::string(report_page_css()) + "</style>\n</head>\n<body>\n";
  page += "<noscript>This report draws its players, tables and charts with JavaScript; the same numbers are in "
          "report.md and report.json beside it.</noscript>\n<div id=\"app\"></div>\n";
  page += "<script type=\"application/json\" id=\"mg-data\">" + script_safe(report_json(r).dump()) + "</script>\n";
  page += "<script>\n" + std::string(report_page_js()) + "</script>\n</body>\n</html>\n";
  return page;
}

void write_html_report(const std::string& path, const HtmlReport& r) { write_file_atomically(path, html_report(r)); }

}  // namespace mg
