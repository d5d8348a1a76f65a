#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, TokenizeOptions& o) {
  b.field("output", o.output);
  b.field("crop", o.crop).one_of({"floor"});
  b.field("augment_crops", o.augment_crops).min(0).max(64);
  b.field("crop_min_frames", o.crop_min_frames).min(1);
  b.field("batch_frames", o.batch_frames).min(1);
}

}  // namespace mg::config
