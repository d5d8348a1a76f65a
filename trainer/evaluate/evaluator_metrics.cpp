// The T2M-evaluator part of `evaluate` (MOTIONGPT_REFERENCE.md 7.1, 7.3): ground-truth
// and generated (text-only prompt) motions embedded by the motion encoder, captions by
// the text encoder; R-Precision and MM-Dist per batch, FID and Diversity over all.
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "dataprep/npy/npy.h"
#include "trainer/evaluate/metrics.h"
#include "trainer/evaluate/report.h"
#include "trainer/evaluate/t2m_evaluator.h"
#include "trainer/evaluate/text_features.h"

namespace mg {
namespace {

// Evaluator-normalized (B, 196, D) batch of features that are VQ-normalized.
torch::Tensor evaluator_batch(const std::vector<const std::vector<float>*>& feats, const EvaluateJob& job,
                              const std::vector<float>& emean, const std::vector<float>& estd,
                              std::vector<int64_t>& lengths) {
  const int dim = int(job.generate.mean.size());
  const int64_t max_frames = 196;
  auto out = torch::zeros({int64_t(feats.size()), max_frames, dim});
  lengths.clear();
  for (size_t i = 0; i < feats.size(); ++i) {
    const int64_t frames = std::min<int64_t>(max_frames, int64_t(feats[i]->size()) / dim);
    lengths.push_back(frames);
    auto acc = out[int64_t(i)];
    for (int64_t f = 0; f < frames; ++f)
      for (int d = 0; d < dim; ++d) {
        const double raw = double((*feats[i])[size_t(f * dim + d)]) * job.generate.std[size_t(d)] + job.generate.mean[size_t(d)];
        acc[f][d] = float((raw - emean[size_t(d)]) / estd[size_t(d)]);
      }
  }
  return out;
}

// MultiModality: mm_generations samples for each of the first mm_texts captions.
void add_multimodality(const EvaluateJob& job, T2mEvaluator& ev, const std::vector<float>& emean,
                       const std::vector<float>& estd, const std::vector<EvalItem>& items,
                       EvaluateReport& report) {
  const EvaluateOptions& o = job.opts;
  const int64_t texts = std::min<int64_t>(o.mm_texts, int64_t(items.size()));
  std::vector<PromptSpec> prompts;
  for (int64_t t = 0; t < texts; ++t)
    for (int64_t g = 0; g < o.mm_generations; ++g)
      prompts.push_back({"mm" + std::to_string(t) + "_" + std::to_string(g), items[size_t(t)].caption,
                         TaskKind::T2M, {}});
  auto results = run_generate(job.generate, prompts, false);
  const int dim = int(job.generate.mean.size());
  std::vector<std::vector<float>> norm(results.size());
  std::vector<const std::vector<float>*> ptrs;
  for (size_t i = 0; i < results.size(); ++i) {
    norm[i] = results[i].features;
    for (size_t v = 0; v < norm[i].size(); ++v)
      norm[i][v] = float((norm[i][v] - job.generate.mean[v % size_t(dim)]) / job.generate.std[v % size_t(dim)]);
    if (norm[i].empty()) norm[i].assign(size_t(4 * dim), 0.f);
    ptrs.push_back(&norm[i]);
  }
  std::vector<int64_t> lengths;
  auto emb = ev.embed_motions(evaluator_batch(ptrs, job, emean, estd, lengths), torch::tensor(lengths));
  const double mm = multimodality(emb.reshape({texts, o.mm_generations, emb.size(1)}), int(o.mm_pairs),
                                  job.generate.seed);
  report.t2m_metrics["MultiModality"] = {mm, 0.0};
}

}  // namespace

void add_evaluator_metrics(const EvaluateJob& job, const MotionsFile& motions,
                           const std::vector<EvalItem>& items, EvaluateReport& report) {
  const EvaluateOptions& o = job.opts;
  if (o.evaluator.empty()) {
    report.evaluator_note =
        "No T2M evaluator weights are configured (evaluate.evaluator), so FID, R-Precision, "
        "MM-Dist, Diversity and MultiModality were not computed. Convert the released "
        "text_mot_match/model/finest.tar to safetensors and import it with `motiongpt "
        "evaluator-import` (README, \"Evaluation\").";
    return;
  }
  if (int64_t(items.size()) < o.batch)
    throw bad_input("evaluation needs at least one full batch of " + std::to_string(o.batch) + " items")
        .field("evaluate.batch");
  T2mEvaluator ev(motions.feature_dim);
  ev.load(o.evaluator);
  WordVectors wv(o.glove_vectors, o.glove_words);
  std::vector<float> emean = read_npy_f32(o.evaluator_mean), estd = read_npy_f32(o.evaluator_std);
  if (int(emean.size()) != motions.feature_dim || int(estd.size()) != motions.feature_dim)
    throw bad_input("evaluator statistics do not match the feature dim").file(o.evaluator_mean);
  std::map<std::string, std::vector<double>> runs;
  for (int64_t rep = 0; rep < o.repeats; ++rep) {
    std::vector<PromptSpec> prompts;
    for (size_t i = 0; i < items.size(); ++i)
      prompts.push_back({"t" + std::to_string(i), items[i].caption, TaskKind::T2M, {}});
    GenerateJob gen = job.generate;
    gen.seed = job.generate.seed + 104729 * uint64_t(rep + 1);
    auto results = run_generate(gen, prompts, false);
    std::vector<torch::Tensor> gt_emb, gen_emb;
    double mm = 0, mm_real = 0;
    std::vector<int64_t> hits(3, 0), hits_real(3, 0);
    const size_t batches = items.size() / size_t(o.batch);
    for (size_t b = 0; b < batches; ++b) {
      std::vector<const std::vector<float>*> gt, ge;
      std::vector<float> words, pos;
      std::vector<int64_t> tlen;
      std::vector<std::vector<float>> gen_norm(size_t(o.batch));
      for (size_t k = 0; k < size_t(o.batch); ++k) {
        const size_t i = b * size_t(o.batch) + k;
        gt.push_back(&items[i].features);
        gen_norm[k] = results[i].features;
        const int dim = motions.feature_dim;
        for (size_t v = 0; v < gen_norm[k].size(); ++v)
          gen_norm[k][v] = float((gen_norm[k][v] - job.generate.mean[v % size_t(dim)]) / job.generate.std[v % size_t(dim)]);
        if (gen_norm[k].empty()) gen_norm[k].assign(size_t(4 * dim), 0.f);
        ge.push_back(&gen_norm[k]);
        EncodedText t = encode_caption_tokens(items[i].tokens, wv);
        words.insert(words.end(), t.words.begin(), t.words.end());
        pos.insert(pos.end(), t.pos.begin(), t.pos.end());
        tlen.push_back(t.length);
      }
      std::vector<int64_t> lg, lz;
      auto mg_ = ev.embed_motions(evaluator_batch(gt, job, emean, estd, lg), torch::tensor(lg));
      auto mz = ev.embed_motions(evaluator_batch(ge, job, emean, estd, lz), torch::tensor(lz));
      const int64_t B = o.batch;
      auto te = ev.embed_texts(torch::from_blob(words.data(), {B, 22, wv.dim()}).clone(),
                               torch::from_blob(pos.data(), {B, 22, 15}).clone(), torch::tensor(tlen));
      auto d = euclidean_distance_matrix(te, mz), dr = euclidean_distance_matrix(te, mg_);
      auto h = r_precision_hits(d), hr = r_precision_hits(dr);
      for (int k = 0; k < 3; ++k) { hits[size_t(k)] += h[size_t(k)]; hits_real[size_t(k)] += hr[size_t(k)]; }
      mm += matching_distance_sum(d);
      mm_real += matching_distance_sum(dr);
      gt_emb.push_back(mg_);
      gen_emb.push_back(mz);
    }
    const double n = double(batches * size_t(o.batch));
    auto all_gt = torch::cat(gt_emb), all_gen = torch::cat(gen_emb);
    runs["FID"].push_back(frechet_distance(all_gt, all_gen));
    runs["MM-Dist"].push_back(mm / n);
    runs["MM-Dist (real)"].push_back(mm_real / n);
    for (int k = 0; k < 3; ++k) {
      runs["R-Precision top-" + std::to_string(k + 1)].push_back(double(hits[size_t(k)]) / n);
      runs["R-Precision top-" + std::to_string(k + 1) + " (real)"].push_back(double(hits_real[size_t(k)]) / n);
    }
    runs["Diversity"].push_back(diversity(all_gen, int(o.diversity_pairs), gen.seed));
    runs["Diversity (real)"].push_back(diversity(all_gt, int(o.diversity_pairs), gen.seed));
  }
  for (const auto& [k, v] : runs) {
    MeanInterval m = mean_interval(v);
    report.t2m_metrics[k] = {m.mean, m.interval};
  }
  if (o.mm_texts > 0) add_multimodality(job, ev, emean, estd, items, report);
}

}  // namespace mg
