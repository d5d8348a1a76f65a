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

// Copy 0 keeps the id (and the framing draws) of a dataset without copies.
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

int val_count(const SyntheticOptions& o) {
  return static_cast<int>(std::lround(o.clips_per_family * o.val_fraction));
}

// Per clip index of `family`: 'v' (val), 'e' (test) or 't' (train), from the family's
// seeded shuffle.
std::vector<char> split_letters(const SyntheticOptions& o, int family) {
  const int n = o.clips_per_family, n_val = val_count(o);
  synth::Rng rng(static_cast<uint64_t>(o.seed), kSplitStream + family, 0);
  const std::vector<int64_t> order = shuffled_range(n, rng);
  std::vector<char> which(n, 't');
  for (int i = 0; i < n_val; ++i) which[order[i]] = 'v';
  for (int i = n_val; i < std::min(n, 2 * n_val); ++i) which[order[i]] = 'e';
  return which;
}

int copies_of(const SyntheticOptions& o, char split) { return split == 't' ? o.framings : 1; }

int64_t clips_per_family(const SyntheticOptions& o) {
  const int n = o.clips_per_family, held_out = std::min(n, 2 * val_count(o));
  return int64_t(n) + int64_t(n - held_out) * (o.framings - 1);
}

// Copy c takes lead-in draw (c + 1) / 2 and tail draw c / 2: copies 0 and 1 share a tail,
// 1 and 2 a lead-in, and so on, so that for each copy another one differs from it in only
// one end, and only the condition can say which.
synth::Rng framing_rng(const SyntheticOptions& o, int family, int index, int copy, bool tail) {
  const uint64_t draw = tail ? uint64_t(copy) / 2 : (uint64_t(copy) + 1) / 2;
  return synth::Rng(uint64_t(o.seed), {kFramingStream + uint64_t(family), uint64_t(index), uint64_t(tail), draw});
}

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
  return static_cast<int64_t>(families().size()) * clips_per_family(opts);
}

RawClip synthetic_clip(const SyntheticOptions& opts, int64_t k) {
  if (k < 0 || k >= synthetic_clip_count(opts))
    throw internal_error("synthetic clip index " + std::to_string(k) + " out of range");
  const int64_t per_family = clips_per_family(opts);
  const int family = static_cast<int>(k / per_family);
  // Within a family: each index's copies one after the other.
  int index = static_cast<int>(k % per_family), copy = 0;
  if (opts.framings > 1) {
    int64_t rest = k % per_family;
    const std::vector<char> which = split_letters(opts, family);
    for (index = 0; rest >= copies_of(opts, which[index]); ++index) rest -= copies_of(opts, which[index]);
    copy = static_cast<int>(rest);
  }
  synth::Rng rng(static_cast<uint64_t>(opts.seed), family, index);
  synth::SynthClip made;
  families()[family].build(rng, &made);
  synth::Rng lead = framing_rng(opts, family, index, copy, false);
  synth::Rng tail = framing_rng(opts, family, index, copy, true);
  RawClip clip;
  clip.id = clip_id(family, index, copy);
  clip.source_file = "synthetic(seed=" + std::to_string(opts.seed) + ")/" + clip.id;
  synth::write_positions(synth::frame(lead, tail, made.action, opts.framing), &clip);
  clip.captions = std::move(made.captions);
  return clip;
}

std::map<std::string, std::vector<std::string>> synthetic_splits(const SyntheticOptions& opts) {
  validate(opts);
  std::map<std::string, std::vector<std::string>> splits = {{"train", {}}, {"val", {}}, {"test", {}}};
  for (int f = 0; f < static_cast<int>(families().size()); ++f) {
    const std::vector<char> which = split_letters(opts, f);
    for (int i = 0; i < opts.clips_per_family; ++i)
      for (int copy = 0; copy < copies_of(opts, which[i]); ++copy)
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
