#pragma once
// `finetune: — data-parallel LoRA fine-tuning (issue 6)
#include <string>
#include <vector>

namespace mg {

struct FinetuneOptions {
};

}  // namespace mg
