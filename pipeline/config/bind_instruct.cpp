#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, InstructOptions& o) {
}

}  // namespace mg::config
