#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, EvaluateOptions& o) {
}

}  // namespace mg::config
