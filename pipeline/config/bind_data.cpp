#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, PrepareOptions& o) {
  b.field("source", o.source).one_of({"humanml3d", "kit", "bvh", "amass", "synthetic"});
  b.field("root", o.root);
  b.field("input", o.input).one_of({"joints", "features"});
  b.field("mirror", o.mirror);
  b.field("annotations", o.annotations);
  b.field("target_file", o.target_file);
  b.field("threads", o.threads).min(0).max(256);
  b.field("min_len", o.min_len).min(0);
  b.field("max_len", o.max_len).min(2);
  b.field("stats", o.stats).one_of({"dataset", "meta"});
  b.field("mean_file", o.mean_file);
  b.field("std_file", o.std_file);
  b.field("output", o.output);
  b.section("synthetic", [&](Binder& s) {
    s.field("clips_per_family", o.synthetic.clips_per_family).min(1);
    s.field("seed", o.synthetic.seed).min(0);
    s.field("val_fraction", o.synthetic.val_fraction).min(0.0).max(0.45);
    s.field("framing", o.synthetic.framing).min(0.0).max(1.0);
    s.field("framings", o.synthetic.framings).min(1).max(64);
  });
  b.section("bvh", [&](Binder& s) {
    s.field("dir", o.bvh.dir);
    s.field("captions", o.bvh.captions);
    s.field("scale", o.bvh.scale).min(0.0);
  });
  b.section("amass", [&](Binder& s) {
    s.field("dir", o.amass.dir);
    s.field("index", o.amass.index);
    s.field("humanact12", o.amass.humanact12);
    s.field("male_model", o.amass.male_model);
    s.field("female_model", o.amass.female_model);
    s.field("neutral_model", o.amass.neutral_model);
    s.field("captions", o.amass.captions);
    s.field("resample", o.amass.resample).one_of({"stride", "interpolate"});
  });
}

}  // namespace mg::config
