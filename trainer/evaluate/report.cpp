#include "trainer/evaluate/report.h"

#include <cstdio>

#include "core/atomic_file.h"
#include "core/json.h"
#include "trainer/evaluate/metrics.h"

namespace mg {
namespace {

MetricValue over_repeats(const std::vector<double>& v, int64_t per_repeat) {
  std::vector<double> means;
  for (size_t b = 0; b + size_t(per_repeat) <= v.size(); b += size_t(per_repeat)) {
    double s = 0;
    for (size_t i = b; i < b + size_t(per_repeat); ++i) s += v[i];
    means.push_back(s / double(per_repeat));
  }
  MeanInterval m = mean_interval(means);
  return {m.mean, m.interval};
}

// null for a metric that could not be computed (NaN), as report.json documents.
Json value_json(const MetricValue& v) {
  Json j = Json::object();
  j["mean"] = Json::number_or_null(v.mean);
  j["interval95"] = Json::number_or_null(v.interval);
  return j;
}

std::string fmt(const MetricValue& v, int repeats) {
  char buf[64];
  if (repeats > 1) std::snprintf(buf, sizeof buf, "%.4f ± %.4f", v.mean, v.interval);
  else std::snprintf(buf, sizeof buf, "%.4f", v.mean);
  return buf;
}

}  // namespace

TaskConsistency summarize_consistency(const std::string& task, const std::vector<double>& recon,
                                      const std::vector<double>& vel, const std::vector<double>& recon_text,
                                      const std::vector<double>& vel_text, const std::vector<double>& recon_vq,
                                      const std::vector<double>& vel_vq, int64_t failures,
                                      int64_t failures_text, int64_t per_repeat) {
  TaskConsistency t;
  t.task = task;
  t.items = per_repeat;
  t.recon = over_repeats(recon, per_repeat);
  t.vel = over_repeats(vel, per_repeat);
  t.recon_text = over_repeats(recon_text, per_repeat);
  t.vel_text = over_repeats(vel_text, per_repeat);
  t.recon_vq = over_repeats(recon_vq, per_repeat);
  t.vel_vq = over_repeats(vel_vq, per_repeat);
  t.parse_failures = failures;
  t.parse_failures_text = failures_text;
  return t;
}

std::string report_markdown(const EvaluateReport& r, const std::string& title) {
  const int reps = int(r.repeats);
  std::string md = "# " + title + "\n\n" + std::to_string(r.items) + " test motions, " +
                   std::to_string(r.repeats) + " repeat(s)" +
                   (reps > 1 ? "; values are mean ± 95% interval over repeats" : "") + ".\n\n";
  md += "## Pose consistency (Table 5 protocol; normalized features, lower is better)\n\n"
        "| task | Recon text-only | Recon + condition | change | Vel text-only | Vel + condition | "
        "VQ floor Recon / Vel | unparsed (cond / text) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& t : r.tasks) {
    char change[32];
    std::snprintf(change, sizeof change, "%+.1f%%",
                  t.recon_text.mean > 0 ? 100.0 * (t.recon.mean / t.recon_text.mean - 1) : 0.0);
    md += "| " + t.task + " | " + fmt(t.recon_text, reps) + " | " + fmt(t.recon, reps) + " | " + change +
          " | " + fmt(t.vel_text, reps) + " | " + fmt(t.vel, reps) + " | " + fmt(t.recon_vq, 1) + " / " +
          fmt(t.vel_vq, 1) + " | " + std::to_string(t.parse_failures) + " / " +
          std::to_string(t.parse_failures_text) + " |\n";
  }
  md += "\n## Text-to-motion metrics (T2M evaluator)\n\n";
  if (r.t2m_metrics.empty()) {
    md += r.evaluator_note + "\n";
  } else {
    md += "| metric | value |\n|---|---|\n";
    for (const auto& [k, v] : r.t2m_metrics) md += "| " + k + " | " + fmt(v, reps) + " |\n";
  }
  return md;
}

void write_report(const std::string& dir, const EvaluateReport& r) {
  make_dirs(dir);
  Json j = Json::object();
  j["items"] = r.items;
  j["repeats"] = r.repeats;
  Json tasks = Json::array();
  for (const auto& t : r.tasks) {
    Json o = Json::object();
    o["task"] = t.task;
    o["recon"] = value_json(t.recon);
    o["vel"] = value_json(t.vel);
    o["recon_text_only"] = value_json(t.recon_text);
    o["vel_text_only"] = value_json(t.vel_text);
    o["recon_vq_floor"] = value_json(t.recon_vq);
    o["vel_vq_floor"] = value_json(t.vel_vq);
    o["parse_failures"] = t.parse_failures;
    o["parse_failures_text_only"] = t.parse_failures_text;
    tasks.push_back(o);
  }
  j["pose_consistency"] = tasks;
  Json m = Json::object();
  for (const auto& [k, v] : r.t2m_metrics) m[k] = value_json(v);
  j["t2m_metrics"] = m;
  j["evaluator_note"] = r.evaluator_note;
  write_file_atomically(dir + "/report.json", j.dump(2) + "\n");
  write_file_atomically(dir + "/report.md", report_markdown(r, "MotionGPT evaluation"));
}

}  // namespace mg
