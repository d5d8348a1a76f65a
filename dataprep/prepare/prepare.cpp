#include "dataprep/prepare/prepare.h"

#include "dataprep/core/error.h"

namespace mg {

PrepareReport run_prepare(const PrepareOptions& opts, const std::string& output_path) {
  throw internal_error("prepare: under construction");
}

std::vector<std::string> prepare_inputs(const PrepareOptions& opts) { return {}; }

}  // namespace mg
