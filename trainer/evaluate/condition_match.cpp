#include "trainer/evaluate/condition_match.h"

#include <algorithm>

#include "core/error.h"

#include "trainer/generate/sample_writer.h"

namespace mg {

namespace {
bool starts_with(const std::vector<int64_t>& a, const int64_t* c, size_t n) {
  return a.size() >= n && std::equal(c, c + n, a.begin());
}
bool ends_with(const std::vector<int64_t>& a, const int64_t* c, size_t n) {
  return a.size() >= n && std::equal(c, c + n, a.end() - long(n));
}
}  // namespace

bool reproduces_condition(TaskKind task, const std::vector<int64_t>& answer, const std::vector<int64_t>& condition,
                          const ConditionSplit& split) {
  switch (condition_shape(task)) {
    case TaskKind::T2M:
      return true;
    case TaskKind::Init:
      return starts_with(answer, condition.data(), condition.size());
    case TaskKind::Last:
      return ends_with(answer, condition.data(), condition.size());
    case TaskKind::Key:
      return key_windows(answer, condition).size() == condition.size();
    case TaskKind::Inbetween: {
      const size_t first = std::min(condition.size(), size_t(split.init_codes));
      const size_t last = std::min(condition.size() - first, size_t(split.last_codes));
      return starts_with(answer, condition.data(), first) &&
             ends_with(answer, condition.data() + condition.size() - last, last);
    }
    default:
      break;
  }
  throw internal_error(std::string("reproduces_condition: task ") + task_name(task) + " answers no pose condition");
}

}  // namespace mg
