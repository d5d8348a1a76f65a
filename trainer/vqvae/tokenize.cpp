#include "trainer/vqvae/tokenize.h"

#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>

#include "core/error.h"
#include "core/progress.h"
#include "core/file_digest_cache.h"
#include "core/random.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/motion/normalization.h"
#include "trainer/runtime/compute_threads.h"
#include "trainer/runtime/device.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_weights.h"

namespace mg {
namespace {

// One encoded window: rows [start, start + frames) of clip `clip`.
struct Window {
  int64_t clip = 0, start = 0, frames = 0;
  int crop = -1;  // -1 = the whole (floored) clip, k = augmentation crop k
};

std::vector<Window> plan_windows(const MotionsFile& m, const TokenizeJob& job, int ds,
                                 int64_t* skipped) {
  std::vector<Window> w;
  const int64_t min_len = std::max<int64_t>(ds, (job.opts.crop_min_frames + ds - 1) / ds * ds);
  for (int64_t c = 0; c < m.clips(); ++c) {
    const int64_t rows = m.rows(c), full = rows / ds * ds;
    if (full == 0) { ++*skipped; continue; }
    w.push_back({c, 0, full, -1});
    if (job.opts.augment_crops == 0 || full < min_len) continue;
    // Crops of clip c depend only on (seed, c): adding clips does not change them.
    SplitMix64 rng(job.seed, {4, uint64_t(c)});
    for (int k = 0; k < job.opts.augment_crops; ++k) {
      const int64_t choices = (full - min_len) / ds + 1;
      const int64_t len = min_len + int64_t(rng.below(uint64_t(choices))) * ds;
      const int64_t start = int64_t(rng.below(uint64_t(rows - len + 1)));
      w.push_back({c, start, len, k});
    }
  }
  return w;
}

// Encodes windows of equal length together (no padding, so batching cannot change a
// code); `codes[i]` receives window i's codes. Each window's rows are read from the file
// as its batch is built: memory holds one batch, not the dataset.
void encode_all(Vqvae& model, const MotionsFile& m, const MotionRowsReader& rows, const std::vector<Window>& w,
                int batch_frames, const torch::Device& dev, std::vector<std::vector<int16_t>>& codes) {
  const int dim = m.feature_dim;
  std::vector<size_t> order(w.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return w[a].frames < w[b].frames; });
  codes.assign(w.size(), {});
  Progress progress("tokenize", int64_t(w.size()), "clips");
  for (size_t i = 0; i < order.size();) {
    const int64_t frames = w[order[i]].frames;
    size_t j = i;
    while (j < order.size() && w[order[j]].frames == frames &&
           (j == i || int64_t(j - i + 1) * frames <= batch_frames))
      ++j;
    auto x = torch::empty({int64_t(j - i), frames, dim});  // (N, T, F)
    float* dst = x.data_ptr<float>();
    for (size_t k = i; k < j; ++k) {
      const Window& win = w[order[k]];
      const std::vector<float> src = rows.rows(win.clip, win.start, frames);
      std::copy(src.begin(), src.end(), dst + (k - i) * frames * dim);
    }
    normalize_rows(dst, int64_t(j - i) * frames, dim, m.mean, m.std);
    auto c = model->encode(x.to(dev)).to(torch::kCPU).contiguous();  // (N, L)
    const int64_t len = c.size(1);
    for (size_t k = i; k < j; ++k) {
      const int64_t* row = c.data_ptr<int64_t>() + (k - i) * len;
      codes[order[k]].assign(row, row + len);
    }
    progress.advance(int64_t(j - i));
    i = j;
  }
  progress.finish();
}

CodesFile assemble(const MotionsFile& m, const std::vector<Window>& w,
                   std::vector<std::vector<int16_t>>& codes) {
  CodesFile out;
  out.offsets.push_back(0);
  std::vector<std::vector<int32_t>> seqs_of_clip(m.clips());
  for (size_t i = 0; i < w.size(); ++i) {
    const std::string& id = m.ids[w[i].clip];
    out.ids.push_back(w[i].crop < 0 ? id : id + "#crop" + std::to_string(w[i].crop));
    out.motion.push_back(int32_t(w[i].clip));
    out.start.push_back(int32_t(w[i].start));
    out.codes.insert(out.codes.end(), codes[i].begin(), codes[i].end());
    out.offsets.push_back(int64_t(out.codes.size()));
    seqs_of_clip[w[i].clip].push_back(int32_t(i));
  }
  for (const auto& [name, clips] : m.splits) {
    auto& idx = out.splits[name];
    for (int32_t c : clips) idx.insert(idx.end(), seqs_of_clip[c].begin(), seqs_of_clip[c].end());
  }
  return out;
}

void check_dims(const Vqvae& model, const MotionsFile& m, const std::string& motions,
                const std::string& weights) {
  if (model->feature_dim != m.feature_dim)
    throw bad_input("features have " + std::to_string(m.feature_dim) + " dims but the VQ-VAE weights " +
                    weights + " expect " + std::to_string(model->feature_dim))
        .file(motions).field("@feature_dim")
        .hint("use weights trained on this dataset (HumanML3D 263, KIT-ML 251)");
}

}  // namespace

TokenizeReport run_tokenize(const TokenizeJob& job) {
  set_compute_threads(threads_per_process(job.threads, 1));
  const torch::Device dev = resolve_device(job.device);
  const MotionsFile m = read_motions_index(job.motions_path);
  check_stats(m.mean, m.std, m.feature_dim, job.motions_path);
  Vqvae model = load_vqvae(job.weights_path, job.model, dev);
  check_dims(model, m, job.motions_path, job.weights_path);
  const int ds = job.model.downsample();

  TokenizeReport r;
  r.clips = m.clips();
  std::vector<Window> windows = plan_windows(m, job, ds, &r.skipped);
  if (r.skipped > 0) spdlog::warn("tokenize: {} clips shorter than {} frames skipped", r.skipped, ds);
  std::vector<std::vector<int16_t>> codes;
  auto t0 = std::chrono::steady_clock::now();
  encode_all(model, m, MotionRowsReader(job.motions_path, m), windows, std::max(job.opts.batch_frames, 1), dev,
             codes);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  CodesFile out = assemble(m, windows, codes);
  out.codebook_size = job.model.nb_code;
  out.downsample = ds;
  out.vqvae_sha256 = cached_sha256_file(job.weights_path);
  out.motions_sha256 = cached_sha256_file(job.motions_path);
  out.config_yaml = job.config_yaml;
  write_codes(job.output_path, out);
  r.sequences = out.sequences();
  r.codes = int64_t(out.codes.size());
  return r;
}

}  // namespace mg
