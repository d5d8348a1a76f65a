// The synthetic dataset: family table, clip ids, seeded per-clip generation, splits.
#include "dataprep/synthetic/synthetic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "dataprep/synthetic/synthetic_family.h"

namespace mg {
namespace {

struct Family {
  const char* name;
  void (*build)(synth::Rng&, synth::SynthClip*);
};

const std::vector<Family>& families() {
  static const std::vector<Family> kFamilies = {
      {"walk", synth::build_walk},         {"run", synth::build_run},
      {"jump", synth::build_jump},         {"turn", synth::build_turn},
      {"sidestep", synth::build_sidestep}, {"wave", synth::build_wave},
      {"squat", synth::build_squat},       {"kick", synth::build_kick},
      {"punch", synth::build_punch},       {"raise_arms", synth::build_raise_arms}};
  return kFamilies;
}

void validate(const SyntheticOptions& o) {
  if (o.clips_per_family < 1)
    throw bad_input("must be at least 1, got " + std::to_string(o.clips_per_family))
        .field("data.synthetic.clips_per_family");
  if (!(o.val_fraction >= 0 && o.val_fraction < 0.5))
    throw bad_input("must be in [0, 0.5) (the same share goes to test)")
        .field("data.synthetic.val_fraction");
  if (!(o.framing >= 0 && o.framing <= 1))
    throw bad_input("must be in [0, 1]").field("data.synthetic.framing");
  if (o.framings < 1 || o.framings > 64)
    throw bad_input("must be in [1, 64], got " + std::to_string(o.framings)).field("data.synthetic.framings");
}

// Copy 0 keeps the id (and the framing stream) of a dataset without copies.
std::string clip_id(int family, int index, int copy) {
  char buf[80];
  if (copy == 0)
    std::snprintf(buf, sizeof buf, "%s_%04d", families()[family].name, index);
  else
    std::snprintf(buf, sizeof buf, "%s_%04d_f%d", families()[family].name, index, copy);
  return buf;
}

// Streams that no clip's action stream shares (family ids offset): the split shuffles
// and the framing, which is drawn apart from the action so that turning it off leaves
// every action (and caption) as it was.
constexpr uint64_t kSplitStream = 1000, kFramingStream = 2000;

}  // namespace

const std::vector<std::string>& synthetic_families() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> v;
    for (const Family& f : families()) v.push_back(f.name);
    return v;
  }();
  return kNames;
}

int64_t synthetic_clip_count(const SyntheticOptions& opts) {
  validate(opts);
  return static_cast<int64_t>(families().size()) * opts.clips_per_family * opts.framings;
}

RawClip synthetic_clip(const SyntheticOptions& opts, int64_t k) {
  if (k < 0 || k >= synthetic_clip_count(opts))
    throw internal_error("synthetic clip index " + std::to_string(k) + " out of range");
  const int64_t per_family = int64_t(opts.clips_per_family) * opts.framings;
  const int family = static_cast<int>(k / per_family);
  const int index = static_cast<int>(k % per_family / opts.framings);
  const int copy = static_cast<int>(k % opts.framings);
  synth::Rng rng(static_cast<uint64_t>(opts.seed), family, index);
  synth::SynthClip made;
  families()[family].build(rng, &made);
  const uint64_t stream = kFramingStream + uint64_t(family);
  synth::Rng framing = copy == 0 ? synth::Rng(uint64_t(opts.seed), {stream, uint64_t(index)})
                                 : synth::Rng(uint64_t(opts.seed), {stream, uint64_t(index), uint64_t(copy)});
  RawClip clip;
  clip.id = clip_id(family, index, copy);
  clip.source_file = "synthetic(seed=" + std::to_string(opts.seed) + ")/" + clip.id;
  synth::write_positions(synth::frame(framing, made.action, opts.framing), &clip);
  clip.captions = std::move(made.captions);
  return clip;
}

std::map<std::string, std::vector<std::string>> synthetic_splits(const SyntheticOptions& opts) {
  validate(opts);
  const int n = opts.clips_per_family;
  const int n_val = static_cast<int>(std::lround(n * opts.val_fraction));
  std::map<std::string, std::vector<std::string>> splits = {{"train", {}}, {"val", {}}, {"test", {}}};
  for (int f = 0; f < static_cast<int>(families().size()); ++f) {
    synth::Rng rng(static_cast<uint64_t>(opts.seed), kSplitStream + f, 0);
    const std::vector<int64_t> order = shuffled_range(n, rng);
    std::vector<char> which(n, 't');  // per clip index: v(al), e (test), t(rain)
    for (int i = 0; i < n_val; ++i) which[order[i]] = 'v';
    for (int i = n_val; i < std::min(n, 2 * n_val); ++i) which[order[i]] = 'e';
    for (int i = 0; i < n; ++i)
      for (int copy = 0; copy < opts.framings; ++copy)
        splits[which[i] == 'v' ? "val" : which[i] == 'e' ? "test" : "train"].push_back(clip_id(f, i, copy));
  }
  return splits;
}

SyntheticDataset generate_synthetic_dataset(const SyntheticOptions& opts) {
  SyntheticDataset d;
  d.clips = generate_synthetic(opts);
  d.splits = synthetic_splits(opts);
  return d;
}

std::vector<RawClip> generate_synthetic(const SyntheticOptions& opts) {
  const int64_t count = synthetic_clip_count(opts);
  std::vector<RawClip> clips;
  clips.reserve(static_cast<size_t>(count));
  for (int64_t k = 0; k < count; ++k) clips.push_back(synthetic_clip(opts, k));
  return clips;
}

}  // namespace mg
