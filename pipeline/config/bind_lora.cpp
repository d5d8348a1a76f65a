#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, LoraOptions& o) {
}

}  // namespace mg::config
