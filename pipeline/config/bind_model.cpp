#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, ModelOptions& o) {
  b.field("dir", o.dir);
  b.field("tokenizer", o.tokenizer);
  b.field("weights_dtype", o.weights_dtype).one_of({"auto", "float32", "bfloat16", "float16", "int8"});
  b.field("compute_dtype", o.compute_dtype).one_of({"auto", "float32", "bfloat16", "float64"});
  b.field("max_seq_len", o.max_seq_len).min(int64_t(0));
}

}  // namespace mg::config
