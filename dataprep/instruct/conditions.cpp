#include "dataprep/instruct/conditions.h"

#include <algorithm>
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

std::vector<int16_t> choose_condition(TaskKind task, const int16_t* codes, size_t length,
                                      const InstructOptions& o, SplitMix64& rng) {
  if (length == 0) throw internal_error("choose_condition: empty code sequence");
  const size_t first = std::min(length, size_t(o.init_codes));
  const size_t last = std::min(length, size_t(o.last_codes));
  std::vector<int16_t> c;
  switch (task) {
    case TaskKind::T2M:
      break;
    case TaskKind::Init:
      c.assign(codes, codes + first);
      break;
    case TaskKind::Last:
      c.assign(codes + length - last, codes + length);
      break;
    case TaskKind::Key:
      for (size_t p : sample_key_positions(length, o.key_min, o.key_max, rng)) c.push_back(codes[p]);
      break;
    case TaskKind::Inbetween:
      c.assign(codes, codes + first);
      c.insert(c.end(), codes + length - last, codes + length);
      break;
  }
  return c;
}

}  // namespace mg
