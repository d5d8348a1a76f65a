#include <algorithm>

#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, LoraOptions& o) {
  b.field("rank", o.rank).min(int64_t(1));
  b.field("alpha", o.alpha).greater_than(0.0);
  b.field("dropout", o.dropout).min(0.0).max(0.95);
  b.field("targets", o.targets);
  if (b.loading()) {
    static const std::vector<std::string> known = {"q_proj", "k_proj", "v_proj", "o_proj",
                                                   "gate_proj", "up_proj", "down_proj"};
    if (o.targets.empty()) throw bad_input("at least one target is needed").field(b.path_of("targets"));
    for (const auto& t : o.targets)
      if (std::find(known.begin(), known.end(), t) == known.end()) {
        const std::string near = closest(t, known);
        throw bad_input("unknown LoRA target '" + t + "'").field(b.path_of("targets"))
            .hint(near.empty() ? "one of q_proj, k_proj, v_proj, o_proj, gate_proj, up_proj, down_proj"
                               : "did you mean " + near + "?");
      }
  }
  b.field("init_seed", o.init_seed).min(int64_t(0));
  b.field("init_adapter", o.init_adapter);
}

}  // namespace mg::config
