#pragma once
// `lora: — LoRA adapters (issue 5)
#include <string>
#include <vector>

namespace mg {

struct LoraOptions {
};

}  // namespace mg
