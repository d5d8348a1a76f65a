#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, GenerateOptions& o) {
}

}  // namespace mg::config
