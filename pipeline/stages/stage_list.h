#pragma once
// Factories of every stage and command; registry.cpp lists them in pipeline order.
#include <spdlog/spdlog.h>

#include "pipeline/stages/stage.h"

namespace mg {

Stage make_prepare_stage();
Stage make_evaluator_train_stage();
Stage make_vqvae_train_stage();
Stage make_tokenize_stage();
Stage make_instruct_stage();
Stage make_base_lm_stage();
Stage make_finetune_stage();
Stage make_generate_stage();
Stage make_evaluate_stage();
Stage make_config_show_command();
Stage make_vqvae_import_command();
Stage make_decode_command();
Stage make_export_command();
Stage make_lm_command();
Stage make_merge_command();
Stage make_evaluator_import_command();

}  // namespace mg
