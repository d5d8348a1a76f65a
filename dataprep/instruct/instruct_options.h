#pragma once
// `instruct: — instruction datasets (issue 4)
#include <string>
#include <vector>

namespace mg {

struct InstructOptions {
};

}  // namespace mg
