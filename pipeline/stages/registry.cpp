#include "pipeline/stages/stage_list.h"

namespace mg {

const std::vector<Stage>& all_stages() {
  // Pipeline stages in the order `pipeline run` executes them, then commands.
  static const std::vector<Stage> stages = {
      make_prepare_stage(),
      make_evaluator_train_stage(),
      make_vqvae_train_stage(),
      make_tokenize_stage(),
      make_instruct_stage(),
      make_base_lm_stage(),
      make_finetune_stage(),
      make_generate_stage(),
      make_evaluate_stage(),
      make_config_show_command(),
      make_vqvae_import_command(),
      make_decode_command(),
      make_export_command(),
      make_lm_command(),
      make_merge_command(),
      make_evaluator_import_command(),
  };
  return stages;
}

const Stage* find_stage(const std::string& name) {
  for (const auto& s : all_stages())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace mg
