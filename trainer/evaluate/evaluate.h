#pragma once
// `evaluate` (docs/method.md#evaluation): for every test motion and repeat, the text-only
// prompt and each pose task's prompt with the same caption; then
//   - with an evaluator: FID, R-Precision top-1/2/3, MM-Dist, Diversity (and, once,
//     MultiModality) for text-only and every pose task (the paper's Tables 1-2), beside
//     the reference rows: real motions, the VQ-VAE's reconstruction of their codes, and
//     motions decoded from random codes;
//   - for every pose task: Recon / Vel with and without the condition and the VQ floor
//     (Table 5), the share of answers that reproduce the condition at its place, and the
//     share of the text-only-to-floor gap the condition closes;
//   - for m2t (when listed): BLEU-1/4, ROUGE-L, CIDEr-D of the captions against all
//     references and, with an evaluator, their R-Precision and MM-Dist (TM2T protocol).
// Each value is the mean and 95% interval over `repeats`. Writes report.json and
// report.md into the output folder.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "dataprep/instruct/instruct_options.h"
#include "dataprep/render/html_report.h"
#include "trainer/evaluate/answer_source.h"
#include "trainer/evaluate/answer_store.h"
#include "trainer/evaluate/evaluate_items.h"
#include "trainer/evaluate/evaluate_options.h"
#include "trainer/generate/generate.h"

namespace mg {

class Communicator;
class MotionDecoder;
class TextMotionEvaluator;

struct EvaluateJob {
  GenerateJob generate;         // model, adapter, VQ-VAE, sampling (files are not written)
  std::string motions_path, codes_path;
  EvaluateOptions opts;
  InstructOptions instruct;     // condition sizes (init/last codes, key counts)
  std::string output_dir;
  // Training curves shown in report.html.
  std::vector<ChartGroup> curves;
  bool caption_families = false;  // EvaluationInputs::caption_families
  // What the answers depend on (the stage's fingerprint): finished parts are kept in
  // <output_dir>/partial/ under it, and a run with the same one continues from them.
  std::string fingerprint;
};

struct MetricValue {
  double mean = 0, interval = 0;
};

// One row of Tables 1-2: a set of motions scored by the evaluator.
struct MotionRow {
  std::string name;             // "Real motion", "Text-only", "Text + initial pose", ...
  std::string task;             // "" for the reference rows, else t2m / init / last / key
  std::map<std::string, MetricValue> metrics;  // "FID", "R-Precision top-1", ..., "MM-Dist",
                                               // "Diversity", "MultiModality"
};

struct TaskConsistency {
  std::string task;
  int64_t items = 0;
  MetricValue recon, vel;            // with the pose condition
  MetricValue recon_text, vel_text;  // text-only prompt, same caption and windows
  MetricValue recon_vq, vel_vq;      // the VQ-VAE's own reconstruction of the GT codes
  MetricValue reproduced;            // share of answers with the condition at its place
  MetricValue gap_closed;            // (Recon_text - Recon) / (Recon_text - Recon_vq)
  // predict, predict_notext: Recon of the generated part (the windows after the given
  // prefix) with the condition, text-only, and the floor; `recon` is the given part's.
  bool has_continuation = false;
  MetricValue recon_rest, recon_rest_text, recon_rest_vq;
  int64_t parse_failures = 0, parse_failures_text = 0;
};

// m2t (docs/method.md#captioning): the generated captions of the test motions against
// their references.
struct CaptionEvaluation {
  bool measured = false;             // m2t was in evaluate.tasks
  bool asked_once = false;           // greedy captions: repeat 0's scored in every repeat
  int64_t items = 0, parse_failures = 0;
  // "BLEU-1", "BLEU-4", "ROUGE-L", "CIDEr"; with an evaluator "R-Precision top-1/2/3" and
  // "MM-Dist" of the captions against their motions; on synthetic data "Family match".
  std::map<std::string, MetricValue> metrics;
  // The same retrieval scores of the reference captions (the evaluator's ceiling).
  std::map<std::string, MetricValue> reference;
  struct Sample {
    std::string generated;
    std::vector<std::string> references;
    std::string family, truth_family;  // synthetic data only
  };
  std::vector<Sample> samples;       // repeat 0's first evaluate.report_samples items
};

struct SampleAnswer {
  std::string task, caption;
  std::vector<int64_t> condition, answer, truth;
  bool reproduced = false;
  bool parsed = true;
  std::vector<int64_t> condition_windows;  // the answer's windows that show the condition
  // For report.html: the ground truth (its condition frames marked), the answer with the
  // condition, and the text-only answer to the same caption.
  std::vector<ReportFigure> figures;
};

struct EvaluateReport {
  std::vector<MotionRow> rows;       // empty without an evaluator
  std::vector<TaskConsistency> tasks;
  std::vector<SampleAnswer> samples;
  CaptionEvaluation captions;
  std::string evaluator_note;        // why rows are absent
  int64_t items = 0, repeats = 0;
  std::string split = "test";        // where the items come from
  int64_t pool = 32;                 // R-Precision pool size (evaluate.batch)
  // Ended early on a stop request (SIGTERM/SIGINT): nothing above is filled in; the
  // finished parts are in the AnswerStore.
  bool stopped = false;
};

// What an evaluation measures against: the items, the VQ-VAE decoder (for the answers'
// motions, the floor and the random-codes row) and the evaluator (nullptr = none).
struct EvaluationInputs {
  std::vector<EvalItem> items;
  const MotionDecoder* decoder = nullptr;
  TextMotionEvaluator* evaluator = nullptr;
  std::vector<float> mean, std;      // the VQ-VAE normalization
  int64_t max_codes = 49;            // length of the fallback answer for an unparsable one
  uint64_t seed = 1234;
  // The captions are synthetic (data.source: synthetic): each names the motion's family,
  // and m2t reports how often a generated caption names its motion's (caption_family.h).
  bool caption_families = false;
  // Captions are decoded greedily (generate.caption_temperature 0): every repeat would ask
  // the same m2t prompts and get the same captions, so repeat 0's are answered once and
  // scored in every repeat's pools.
  bool greedy_captions = false;
};

// Preemption (docs/method.md#preemptible-evaluation). `store` keeps and gives back the
// answers of finished parts (nullptr: none); `stop` is asked between chunks of prompts and
// must give every rank the same answer (run_evaluate agrees on it over the ranks).
struct EvaluateResume {
  const AnswerStore* store = nullptr;
  bool save = true;                   // write finished parts (rank 0 only under MPI)
  std::function<bool()> stop;         // empty: never stop
};

// The measurement itself, for any answer source (tests use stubs).
EvaluateReport evaluate_answers(const EvaluationInputs& in, AnswerSource& answers, const EvaluateOptions& opts,
                                const InstructOptions& instruct, const EvaluateResume& resume = {});

// Loads everything of `job`, answers with the fine-tuned model (each rank of `comm` its
// share of the prompts, ShardedAnswers), and writes the report on rank 0; every rank
// returns the same report. SIGTERM/SIGINT end it between chunks of prompts with
// report.stopped set; the next run with the same fingerprint continues from the finished
// parts and writes the report an uninterrupted run would.
EvaluateReport run_evaluate(const EvaluateJob& job, Communicator& comm);

}  // namespace mg
