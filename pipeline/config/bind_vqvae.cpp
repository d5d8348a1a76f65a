#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, VqvaeOptions& o) {
}

}  // namespace mg::config
