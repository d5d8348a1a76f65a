#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, TokenizeOptions& o) {
}

}  // namespace mg::config
