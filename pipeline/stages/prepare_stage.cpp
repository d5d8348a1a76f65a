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
      "splits and Mean/Std.";
  s.in_pipeline = true;
  s.sections = {"data"};
  s.inputs = [](const Config& c) { return prepare_inputs(c.data); };
  s.outputs = [](const Config& c) { return std::vector<std::string>{c.in_work_dir(c.data.output)}; };
  s.run = [](const Config& c, const StageArgs&) {
    PrepareReport r = run_prepare(c.data, c.in_work_dir(c.data.output));
    spdlog::info("prepare: {} clips, {} feature rows, {} skipped", r.clips, r.frames, r.skipped);
    return 0;
  };
  return s;
}

}  // namespace mg
