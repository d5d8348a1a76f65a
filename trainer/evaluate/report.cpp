#include "trainer/evaluate/report.h"

#include <cstdio>

#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/json.h"
#include "trainer/generate/sample_writer.h"

namespace mg {
namespace {

const char* const kColumns[] = {"FID",         "R-Precision top-1", "R-Precision top-2", "R-Precision top-3",
                                "MM-Dist",     "Diversity",         "MultiModality"};

// MotionGPT-13B on HumanML3D test with the released evaluator (the paper's Tables 1, 2
// and 5), for comparison only: other data, other evaluator, other model size.
struct PaperRow {
  const char* row;
  const char* values;  // FID / MM-Dist / Diversity
};
const PaperRow kPaperRows[] = {{"Real motion", "0.002 / 2.974 / 9.503"},
                               {"Text-only", "0.567 / 3.775 / 9.006"},
                               {"Text + initial pose", "0.520 / 3.844 / 9.588"},
                               {"Text + last pose", "0.591 / 3.718 / 9.251"},
                               {"Text + key poses", "0.367 / 3.598 / 9.176"}};
struct PaperDrop {
  const char* task;
  const char* drop;  // Recon with the condition vs text-only
};
const PaperDrop kPaperDrops[] = {{"init", "-44%"}, {"last", "-65%"}, {"key", "-33%"}};

std::string fmt(const MetricValue& v, int repeats, const char* spec = "%.3f") {
  char a[32], b[32], zero[32];
  std::snprintf(a, sizeof a, spec, v.mean);
  std::snprintf(b, sizeof b, spec, v.interval);
  std::snprintf(zero, sizeof zero, spec, 0.0);
  // Identical repeats (greedy captions) leave an interval of rounding noise: shown as none.
  if (repeats <= 1 || std::string(b) == zero) return a;
  return std::string(a) + " ± " + b;
}

std::string percent(const MetricValue& v, int repeats) {
  MetricValue p{100 * v.mean, 100 * v.interval};
  return fmt(p, repeats, "%.0f") + "%";
}

std::string codes_text(const std::vector<int64_t>& c, size_t limit = 12) {
  std::string s;
  for (size_t i = 0; i < c.size() && i < limit; ++i) s += (i ? "," : "") + std::to_string(c[i]);
  return c.size() > limit ? s + ",…" : s;
}

// null for a metric that could not be computed (NaN), as report.json documents.
Json value_json(const MetricValue& v) {
  Json j = Json::object();
  j["mean"] = Json::number_or_null(v.mean);
  j["interval95"] = Json::number_or_null(v.interval);
  return j;
}

// What the numbers are over: "64 test motions, 5 repeat(s); values are ...".
std::string scope_of(const EvaluateReport& r) {
  return std::to_string(r.items) + " " + r.split + " motions, " + std::to_string(r.repeats) + " repeat(s)" +
         (r.repeats > 1 ? "; values are mean ± 95% interval over repeats" : "");
}

// The m2t tables: the scores of the generated captions beside the reference captions'
// retrieval scores, and the first repeat's captions beside their references.
std::vector<ReportTable> caption_tables(const CaptionEvaluation& c, int reps, int64_t pool) {
  const bool families = c.metrics.count("Family match") > 0;
  ReportTable scores{"Motion-to-text captioning (m2t)", "", {"captions", "R-Precision top-1 ↑", "top-3 ↑", "MM-Dist ↓",
                     "BLEU-1 ↑", "BLEU-4 ↑", "ROUGE-L ↑", "CIDEr-D ↑"}, {}};
  if (families) scores.header.push_back("family match ↑");
  auto cell = [&](const std::map<std::string, MetricValue>& m, const char* k, bool pct = false) {
    auto it = m.find(k);
    if (it == m.end()) return std::string("–");
    return pct ? percent(it->second, reps) : fmt(it->second, reps);
  };
  for (int row = 0; row < 2; ++row) {
    const auto& m = row == 0 ? c.metrics : c.reference;
    std::vector<std::string> cells = {row == 0 ? "Generated" : "Reference captions", cell(m, "R-Precision top-1"),
                                      cell(m, "R-Precision top-3"), cell(m, "MM-Dist"), cell(m, "BLEU-1"),
                                      cell(m, "BLEU-4"), cell(m, "ROUGE-L"), cell(m, "CIDEr")};
    if (families) cells.push_back(cell(m, "Family match", true));
    scores.rows.push_back(cells);
  }
  scores.note = std::string(c.asked_once ? "Each test motion's codes captioned once (decoded greedily: the same caption "
                                           "in every repeat), the captions scored in every repeat ("
                                         : "Each test motion's codes captioned once per repeat (") +
                std::to_string(c.parse_failures) +
                " caption(s) without EOS or empty). BLEU (corpus, as nltk), ROUGE-L and CIDEr-D (as pycocoevalcap) "
                "against all the motion's reference captions; R-Precision (pools of " + std::to_string(pool) +
                ") and MM-Dist of the captions against their motions with the evaluator, the reference captions' "
                "beside them as the ceiling.";
  if (families)
    scores.note += " Family match: the share of captions that name the motion's action family (the synthetic "
                   "data's captions all name it).";
  std::vector<ReportTable> out = {scores};
  if (!c.samples.empty()) {
    ReportTable samples{"Generated captions (first repeat)", "", {"generated", "references"}, {}};
    if (families) samples.header.push_back("family (generated / motion)");
    for (const CaptionEvaluation::Sample& s : c.samples) {
      std::string refs;
      for (const std::string& x : s.references) refs += (refs.empty() ? "" : " / ") + x;
      std::vector<std::string> cells = {s.generated.empty() ? "(empty)" : s.generated, refs};
      if (families) cells.push_back((s.family.empty() ? "none" : s.family) + " / " + s.truth_family);
      samples.rows.push_back(cells);
    }
    out.push_back(samples);
  }
  return out;
}

Json caption_json(const CaptionEvaluation& c) {
  Json j = Json::object();
  j["items"] = c.items;
  j["parse_failures"] = c.parse_failures;
  Json m = Json::object(), ref = Json::object();
  for (const auto& [k, v] : c.metrics) m[k] = value_json(v);
  for (const auto& [k, v] : c.reference) ref[k] = value_json(v);
  j["metrics"] = m;
  j["reference_captions"] = ref;
  Json samples = Json::array();
  for (const CaptionEvaluation::Sample& s : c.samples) {
    Json o = Json::object();
    o["generated"] = s.generated;
    Json refs = Json::array();
    for (const std::string& x : s.references) refs.push_back(x);
    o["references"] = refs;
    if (!s.truth_family.empty()) o["family"] = s.family, o["motion_family"] = s.truth_family;
    samples.push_back(o);
  }
  j["samples"] = samples;
  return j;
}

}  // namespace

std::vector<ReportTable> report_tables(const EvaluateReport& r) {
  const int reps = int(r.repeats);
  std::vector<ReportTable> tables;
  ReportTable motions{"Text-to-motion and pose-conditioned generation (paper Tables 1-2)", "", {}, {}};
  if (r.rows.empty()) {
    motions.note = r.evaluator_note;
  } else {
    motions.header = {"motions", "FID ↓", "R-Precision top-1 ↑", "top-2 ↑", "top-3 ↑", "MM-Dist ↓", "Diversity",
                      "MultiModality", "paper: FID / MM-Dist / Diversity"};
    for (const MotionRow& row : r.rows) {
      std::vector<std::string> cells = {row.name};
      for (const char* c : kColumns) {
        auto it = row.metrics.find(c);
        cells.push_back(it == row.metrics.end() ? std::string("–") : fmt(it->second, reps));
      }
      std::string paper = "–";
      for (const auto& p : kPaperRows)
        if (row.name == p.row) paper = p.values;
      cells.push_back(paper);
      motions.rows.push_back(cells);
    }
    motions.note = "Reference rows: the real motions (the evaluator's ceiling; no FID, they are its reference), the "
                   "VQ-VAE's reconstruction of their codes (the best a code sequence can do), and motions decoded from "
                   "uniformly random codes (what ignoring the text gives). R-Precision in pools of " +
                   std::to_string(r.pool) + ". The paper's numbers are MotionGPT-13B on HumanML3D with the released "
                   "evaluator: compare directions, not values.";
  }
  tables.push_back(motions);
  ReportTable poses{"Pose conditions (paper Table 5)", "", {"task", "condition reproduced", "Recon text-only",
                    "Recon + condition", "change", "paper change", "VQ floor", "gap closed", "Vel text-only",
                    "Vel + condition", "unparsed (cond / text)"}, {}};
  for (const TaskConsistency& t : r.tasks) {
    char change[32];
    std::snprintf(change, sizeof change, "%+.0f%%", t.recon_text.mean > 0 ? 100.0 * (t.recon.mean / t.recon_text.mean - 1) : 0.0);
    std::string paper = "–";
    for (const auto& p : kPaperDrops)
      if (t.task == p.task) paper = p.drop;
    poses.rows.push_back({t.task, percent(t.reproduced, reps), fmt(t.recon_text, reps), fmt(t.recon, reps), change, paper,
                          fmt(t.recon_vq, reps), percent(t.gap_closed, reps), fmt(t.vel_text, reps), fmt(t.vel, reps),
                          std::to_string(t.parse_failures) + " / " + std::to_string(t.parse_failures_text)});
  }
  poses.note = "Recon / Vel: mean distance of the condition's frames to the generated ones in the normalized feature "
               "space (init: the first 4 frames, last: the last 4, key: each key code's frames against the nearest "
               "generated code window, inbetween: init and last, predict: the given codes' frames). Gap closed = "
               "(Recon text-only - Recon + condition) / (Recon text-only - VQ floor). Condition reproduced: init "
               "and predict answers start with the given codes, last answers end with them, key answers contain them "
               "in order, inbetween answers do both of init and last.";
  tables.push_back(poses);
  ReportTable rest{"Predicted continuations: the generated part", "", {"task", "Recon text-only", "Recon + condition",
                   "change", "VQ floor"}, {}};
  for (const TaskConsistency& t : r.tasks) {
    if (!t.has_continuation) continue;
    char change[32];
    std::snprintf(change, sizeof change, "%+.0f%%",
                  t.recon_rest_text.mean > 0 ? 100.0 * (t.recon_rest.mean / t.recon_rest_text.mean - 1) : 0.0);
    rest.rows.push_back({t.task, fmt(t.recon_rest_text, reps), fmt(t.recon_rest, reps), change, fmt(t.recon_rest_vq, reps)});
  }
  rest.note = "Recon of the frames after the given codes, window by window against the ground truth (a generated "
              "motion shorter than it holds its last window): how near the continuation stays to the motion the "
              "prefix came from.";
  if (!rest.rows.empty()) tables.push_back(rest);
  if (!r.samples.empty()) {
    ReportTable samples{"Sample answers (first repeat)", "", {"task", "caption", "condition", "answer", "ground truth",
                        "reproduced"}, {}};
    for (const SampleAnswer& s : r.samples)
      samples.rows.push_back({s.task, s.caption.empty() ? "(none)" : s.caption, codes_text(s.condition),
                              codes_text(s.answer), codes_text(s.truth), s.reproduced ? "yes" : "no"});
    tables.push_back(samples);
  }
  if (r.captions.measured) {
    for (ReportTable& t : caption_tables(r.captions, reps, r.pool)) tables.push_back(std::move(t));
  }
  return tables;
}

std::string report_markdown(const EvaluateReport& r, const std::string& title) {
  std::string md = "# " + title + "\n\n" + scope_of(r) + ".\n\n";
  for (const ReportTable& t : report_tables(r)) {
    md += "## " + t.title + "\n\n";
    if (!t.header.empty()) {
      std::string rule;
      for (const std::string& h : t.header) md += "| " + h + " ", rule += "|---";
      md += "|\n" + rule + "|\n";
      for (const auto& row : t.rows) {
        for (const std::string& cell : row) md += "| " + cell + " ";
        md += "|\n";
      }
      md += "\n";
    }
    if (!t.note.empty()) md += t.note + "\n\n";
  }
  md += "Made by " + build_version() + ".\n";
  return md;
}

HtmlReport report_page(const EvaluateReport& r, const ReportPageInputs& page) {
  HtmlReport h;
  h.title = "MotionGPT evaluation";
  h.subtitle = "Made by " + build_version() + ".";
  h.notes = {scope_of(r) + ". Each sample plays the ground truth, the answer with the condition and the text-only answer to "
             "the same caption, in sync; orange marks the condition's frames."};
  h.skeleton = page.skeleton;
  h.fps = page.fps;
  h.tables = report_tables(r);
  h.curves = page.curves;
  for (const SampleAnswer& s : r.samples) {
    ReportSample rs;
    rs.name = s.task + " " + std::to_string(h.samples.size() + 1);
    rs.task = s.task;
    rs.caption = s.caption;
    rs.parsed = s.parsed;
    if (!s.parsed) rs.error = "the answer did not parse; the figure decodes the reference's fallback";
    rs.codes = s.answer;
    rs.condition = s.condition;
    rs.condition_code.assign(s.answer.size(), false);
    for (int64_t w : s.condition_windows) rs.condition_code[size_t(w)] = true;
    rs.figures = s.figures;
    h.samples.push_back(std::move(rs));
  }
  return h;
}

void write_report(const std::string& dir, const EvaluateReport& r, const ReportPageInputs& page) {
  make_dirs(dir);
  Json j = Json::object();
  j["format"] = "motiongpt.evaluate_report";
  j["version"] = 2;
  j["items"] = r.items;
  j["split"] = r.split;
  j["r_precision_pool"] = r.pool;
  j["repeats"] = r.repeats;
  Json rows = Json::array();
  for (const MotionRow& row : r.rows) {
    Json o = Json::object();
    o["name"] = row.name;
    o["task"] = row.task;
    Json m = Json::object();
    for (const auto& [k, v] : row.metrics) m[k] = value_json(v);
    o["metrics"] = m;
    rows.push_back(o);
  }
  j["motion_metrics"] = rows;
  Json tasks = Json::array();
  for (const TaskConsistency& t : r.tasks) {
    Json o = Json::object();
    o["task"] = t.task;
    o["items"] = t.items;
    o["recon"] = value_json(t.recon);
    o["vel"] = value_json(t.vel);
    o["recon_text_only"] = value_json(t.recon_text);
    o["vel_text_only"] = value_json(t.vel_text);
    o["recon_vq_floor"] = value_json(t.recon_vq);
    o["vel_vq_floor"] = value_json(t.vel_vq);
    o["condition_reproduced"] = value_json(t.reproduced);
    o["gap_closed"] = value_json(t.gap_closed);
    if (t.has_continuation) {
      Json c = Json::object();
      c["conditioned"] = value_json(t.recon_rest);
      c["text_only"] = value_json(t.recon_rest_text);
      c["vq_floor"] = value_json(t.recon_rest_vq);
      o["recon_generated_part"] = c;
    }
    o["parse_failures"] = t.parse_failures;
    o["parse_failures_text_only"] = t.parse_failures_text;
    tasks.push_back(o);
  }
  j["pose_consistency"] = tasks;
  Json samples = Json::array();
  for (const SampleAnswer& s : r.samples) {
    Json o = Json::object();
    o["task"] = s.task;
    o["caption"] = s.caption;
    o["condition"] = Json::array_of(s.condition);
    o["answer"] = Json::array_of(s.answer);
    o["ground_truth"] = Json::array_of(s.truth);
    o["reproduced"] = s.reproduced;
    samples.push_back(o);
  }
  j["samples"] = samples;
  if (r.captions.measured) j["captioning"] = caption_json(r.captions);
  j["evaluator_note"] = r.evaluator_note;
  j["motiongpt_version"] = build_version();
  write_file_atomically(dir + "/report.json", j.dump(2) + "\n");
  write_file_atomically(dir + "/report.md", report_markdown(r, "MotionGPT evaluation"));
  if (page.skeleton) write_html_report(dir + "/report.html", report_page(r, page));
}

}  // namespace mg
