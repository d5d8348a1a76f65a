#pragma once
// report.html: one self-contained page (docs/formats.md#reporthtml) that plays every
// sample as a 3-D skeleton (orbit, zoom, play/pause, scrubbing, speed; the figures of a
// sample side by side in sync; condition frames and foot contacts marked), lists its
// caption, task, codes and parse status, and holds the metric tables and the training
// curves. Script, style and data are inline; it fetches nothing. Every string from a
// dataset (captions, names, errors) is data: the page sets it as text, never as markup.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/motion/skeleton.h"
#include "dataprep/render/chart.h"

namespace mg {

struct ReportFigure {
  std::string label;                  // "generated", "ground truth", "text-only"
  std::vector<float> joints;          // (frames, J, 3) metres, Y up
  int64_t frames = 0;
  std::vector<uint8_t> contacts;      // (frames) bit k: foot joint k in contact (left
                                      // heel/toe, right heel/toe); empty = unknown
  std::vector<int64_t> condition_frames;  // frames drawn as the pose condition
};

struct ReportSample {
  std::string name, task, caption;
  bool parsed = true;
  std::string error;                  // why the answer did not parse ("" if it did)
  std::vector<int64_t> codes;         // the answer's codes, time order
  std::vector<bool> condition_code;   // (codes) true where a code is a condition code
  std::vector<int64_t> condition;     // the prompt's condition codes
  std::vector<ReportFigure> figures;
};

struct ReportTable {
  std::string title, note;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct ChartGroup {
  std::string title;                  // "fine-tuning", "VQ-VAE"
  std::vector<Chart> charts;
};

struct HtmlReport {
  std::string title, subtitle;        // subtitle: what made it (version)
  std::vector<std::string> notes;     // paragraphs under the title
  const Skeleton* skeleton = nullptr;
  double fps = 20;
  std::vector<ReportTable> tables;
  std::vector<ChartGroup> curves;
  std::vector<ReportSample> samples;
};

// The 16-bit quantization of joints the page stores: per figure and axis, x is kept as
// lo + q * step with q in 0..65535. Returns the largest |decoded - x| over `joints`.
struct QuantizedJoints {
  float lo[3] = {0, 0, 0}, step[3] = {0, 0, 0};
  std::vector<uint16_t> q;            // same layout as the joints
  double max_error = 0;
};
QuantizedJoints quantize_joints(const std::vector<float>& joints);

// Foot-contact bits of feature rows (frames, 12J - 1): the 4 contact channels > 0.5.
std::vector<uint8_t> contact_bits(const float* features, int64_t frames, int dim);

// The page; write_html_report writes it atomically.
std::string html_report(const HtmlReport& report);
void write_html_report(const std::string& path, const HtmlReport& report);

}  // namespace mg
