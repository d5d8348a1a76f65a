// `motiongpt export`: one clip of motions.h5 -> .npy, as HumanML3D-compatible features
// (R, D) or joints (R, J, 3) recovered from the ric group (recover_from_ric).
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/motion/recovery.h"
#include "dataprep/npy/npy.h"
#include "pipeline/stages/stage_list.h"

namespace mg {

Stage make_export_command() {
  Stage s;
  s.name = "export";
  s.summary = "one clip of motions.h5 -> .npy (joints or features)";
  s.usage =
      "Reads clip --id from data.output (<work_dir>/motions.h5) and writes --out as a\n"
      "float32 .npy: --what joints gives (rows, J, 3) positions in metres (KIT: MMM\n"
      "units) recovered with recover_from_ric; --what features gives the raw (rows, D)\n"
      "feature rows (not normalized), as HumanML3D's new_joint_vecs.";
  s.flags = {{"id", "clip id, e.g. 000021 or walk_0003", true, ""},
             {"out", "output .npy path", true, ""},
             {"what", "joints | features", true, "joints"}};
  s.run = [](const Config& c, const StageArgs& a) {
    const std::string id = a.get("id"), out = a.get("out"), what = a.get("what");
    if (id.empty()) throw bad_input("missing clip id").field("--id");
    if (out.empty()) throw bad_input("missing output path").field("--out");
    if (what != "joints" && what != "features")
      throw bad_input("expected joints or features, got '" + what + "'").field("--what");
    MotionClip clip = read_motion_clip(c.in_work_dir(c.data.output), id);
    if (what == "features") {
      write_npy_f32(out, clip.features.data(), {clip.rows, clip.feature_dim});
    } else {
      std::vector<float> joints = recover_from_ric(clip.features.data(), clip.rows, clip.feature_dim);
      write_npy_f32(out, joints.data(), {clip.rows, clip.joints, 3});
    }
    spdlog::info("export: {} ({} rows) -> {} ({})", id, clip.rows, out, what);
    return 0;
  };
  return s;
}

}  // namespace mg
