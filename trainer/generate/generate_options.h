#pragma once
// `generate: — sampling motions (issue 7)
#include <string>
#include <vector>

namespace mg {

struct GenerateOptions {
};

}  // namespace mg
