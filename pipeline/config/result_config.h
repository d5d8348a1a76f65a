#pragma once
// The part of a config that decides a stage's result, as text: one "section.key: value"
// line per setting of the given sections, leaving out the keys that cannot change the
// result (how often to log or checkpoint, where to write, how to launch). The stage
// runner's stamps and the training recipes' resume fingerprints are made of it, so a
// logging-only change neither re-runs a stage nor refuses a resume, and a refusal can
// name the setting that changed.
#include <string>
#include <vector>

#include "pipeline/config/config.h"

namespace mg {

std::string result_config_text(const Config& c, const std::vector<std::string>& sections,
                               const std::vector<std::string>& excluded_keys);

}  // namespace mg
