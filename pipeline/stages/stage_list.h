#pragma once
// Factories of every stage and command; registry.cpp lists them in pipeline order.
#include <spdlog/spdlog.h>

#include "pipeline/stages/stage.h"

namespace mg {

Stage make_prepare_stage();
Stage make_config_show_command();

}  // namespace mg
