#pragma once
// `model: — the base LLaMA and its tokenizer (issue 5)
#include <string>
#include <vector>

namespace mg {

struct ModelOptions {
};

}  // namespace mg
