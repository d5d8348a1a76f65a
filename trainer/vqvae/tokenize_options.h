#pragma once
// `tokenize: — motions -> codes (issue 3)
#include <string>
#include <vector>

namespace mg {

struct TokenizeOptions {
};

}  // namespace mg
