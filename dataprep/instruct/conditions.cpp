#include "dataprep/instruct/conditions.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace mg {

std::vector<size_t> sample_key_positions(size_t length, int key_min, int key_max, SplitMix64& rng) {
  if (length == 0 || key_min < 1 || key_max < key_min)
    throw internal_error("sample_key_positions: bad arguments");
  const size_t k = std::min(length, size_t(rng.between(key_min, key_max)));
  // Partial Fisher-Yates: the first k slots end up a uniform k-subset.
  std::vector<size_t> pos(length);
  std::iota(pos.begin(), pos.end(), size_t(0));
  for (size_t i = 0; i < k; ++i) std::swap(pos[i], pos[i + rng.below(length - i)]);
  pos.resize(k);
  std::sort(pos.begin(), pos.end());
  return pos;
}

size_t predict_codes(size_t length, double min_fraction, double max_fraction, SplitMix64& rng) {
  if (length == 0 || !(min_fraction > 0) || max_fraction < min_fraction || max_fraction >= 1)
    throw internal_error("predict_codes: bad arguments");
  if (length == 1) return 1;
  const double f = rng.uniform(min_fraction, max_fraction);
  return std::clamp<size_t>(size_t(std::lround(f * double(length))), 1, length - 1);
}

std::vector<size_t> condition_positions(TaskKind task, size_t length, const InstructOptions& o,
                                        SplitMix64& rng) {
  if (length == 0) throw internal_error("condition_positions: empty code sequence");
  const size_t first = std::min(length, size_t(o.init_codes));
  const size_t last = std::min(length, size_t(o.last_codes));
  std::vector<size_t> pos;
  auto run = [&pos](size_t begin, size_t end) {
    for (size_t p = begin; p < end; ++p) pos.push_back(p);
  };
  switch (task) {
    case TaskKind::T2M:
      break;
    case TaskKind::M2T:
      run(0, length);
      break;
    case TaskKind::Init:
      run(0, first);
      break;
    case TaskKind::Predict:
    case TaskKind::PredictNoText:
      run(0, predict_codes(length, o.predict_min, o.predict_max, rng));
      break;
    case TaskKind::Last:
      run(length - last, length);
      break;
    case TaskKind::Key:
      pos = sample_key_positions(length, o.key_min, o.key_max, rng);
      break;
    case TaskKind::Inbetween:
    case TaskKind::InbetweenNoText:
      // The first and last runs may overlap in a short sequence: the condition lists
      // both, as the prompt does.
      run(0, first);
      run(length - last, length);
      break;
  }
  return pos;
}

std::vector<int16_t> choose_condition(TaskKind task, const int16_t* codes, size_t length,
                                      const InstructOptions& o, SplitMix64& rng) {
  std::vector<int16_t> c;
  for (size_t p : condition_positions(task, length, o, rng)) c.push_back(codes[p]);
  return c;
}

}  // namespace mg
