#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, FinetuneOptions& o) {
}

}  // namespace mg::config
