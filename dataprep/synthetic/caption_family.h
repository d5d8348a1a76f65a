#pragma once
// The action family a caption of the synthetic data names (docs/method.md#captioning):
// how the demo judges a generated caption, since every synthetic caption names its
// family with its own words ("a person hops forward twice" is a jump, "someone jogs
// forward" a run). The first family whose words the caption holds, in an order that
// puts the families whose words other captions share after them (a run "while turning"
// is a run; a wave "lifts the arm", a raise "both arms").
#include <string>

namespace mg {

// One of synthetic_families(), or "" when the caption names none.
std::string caption_family(const std::string& caption);

}  // namespace mg
