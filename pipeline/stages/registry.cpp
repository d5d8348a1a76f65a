#include "pipeline/stages/stage_list.h"

namespace mg {

const std::vector<Stage>& all_stages() {
  // Pipeline stages in the order `pipeline run` executes them, then commands.
  static const std::vector<Stage> stages = {
      make_prepare_stage(),
      make_config_show_command(),
  };
  return stages;
}

const Stage* find_stage(const std::string& name) {
  for (const auto& s : all_stages())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace mg
