#pragma once
// `evaluate: — metrics and report (issue 7)
#include <string>
#include <vector>

namespace mg {

struct EvaluateOptions {
};

}  // namespace mg
