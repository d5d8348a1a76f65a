#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, ModelOptions& o) {
}

}  // namespace mg::config
