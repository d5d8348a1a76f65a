#include <spdlog/spdlog.h>

#include "dataprep/prepare/prepare.h"
#include "pipeline/stages/stage_list.h"

namespace mg {

Stage make_prepare_stage() {
  Stage s;
  s.name = "prepare";
  s.summary = "dataset (HumanML3D, KIT-ML, BVH or synthetic) -> motions.h5";
  s.usage =
      "Reads the source chosen by data.source and writes data.output (default\n"
      "<work_dir>/motions.h5): packed 263/251-dim features, ids, captions with spans,\n"
      "splits and Mean/Std (dataset and evaluator-meta conventions; data.stats picks\n"
      "/mean,/std). Clips the dataset convention skips (missing files, outside\n"
      "min_len <= rows < max_len, NaN frames, no captions) are counted in warnings;\n"
      "any other bad input stops with exit code 2 and writes nothing.";
  s.in_pipeline = true;
  s.sections = {"data"};
  s.excluded_keys = {"data.threads"};  // the same bytes for any thread count
  s.inputs = [](const Config& c) { return prepare_inputs(c.data); };
  s.outputs = [](const Config& c) { return std::vector<std::string>{c.in_work_dir(c.data.output)}; };
  s.run = [](const Config& c, const StageArgs&) {
    const std::string out = c.in_work_dir(c.data.output);
    PrepareReport r = run_prepare(c.data, out, "# resolved from " + c.source + "\n" + dump_config(c));
    spdlog::info("prepare: wrote {}: {} clips, {} feature rows; {} clips skipped, {} captions dropped",
                 out, r.clips, r.frames, r.skipped, r.dropped_captions);
    if (r.extracted_frames > 0 && r.extract_seconds > 0)
      spdlog::info("prepare: extraction {:.0f} frames/s; read {:.1f} s, extract {:.1f} s, write {:.1f} s",
                   double(r.extracted_frames) / r.extract_seconds, r.read_seconds, r.extract_seconds,
                   r.write_seconds);
    return 0;
  };
  return s;
}

}  // namespace mg
