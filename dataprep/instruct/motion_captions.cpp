#include "dataprep/instruct/motion_captions.h"

#include "dataprep/h5/h5io.h"

namespace mg {
namespace {

constexpr const char* kFormat = "motiongpt.motions";
constexpr int64_t kVersion = 1;

void check_header(const H5File& f, MotionCaptions& m) {
  const std::string format = f.attr_string("/", "format");
  if (format != kFormat)
    throw f.error("@format", "expected \"" + std::string(kFormat) + "\", got \"" + format + "\"")
        .hint("this is not a motions.h5 file");
  const int64_t version = f.attr_int("/", "version");
  if (version != kVersion)
    throw f.error("@version", "expected " + std::to_string(kVersion) + ", got " + std::to_string(version))
        .hint("re-run `motiongpt prepare` with this build");
  m.fps = f.attr_double("/", "fps");
  if (!(m.fps > 0)) throw f.error("@fps", "must be positive");
}

}  // namespace

MotionCaptions read_motion_captions(const std::string& path) {
  H5File f = H5File::open(path);
  MotionCaptions m;
  check_header(f, m);
  m.clips = f.shape("/ids").at(0);
  if (!f.exists("/captions/text") || f.shape("/captions/text").at(0) == 0)
    throw f.error("/captions/text", "the file has no captions")
        .hint("instruction data pairs codes with captions; prepare a dataset that has texts");
  m.text = f.read_strings("/captions/text");
  const int64_t c = m.size();
  m.motion = f.read_1d<int32_t>("/captions/motion", c, "captions");
  m.start = f.read_1d<double>("/captions/start", c, "captions");
  m.end = f.read_1d<double>("/captions/end", c, "captions");
  for (int64_t k = 0; k < c; ++k)
    if (m.motion[k] < 0 || m.motion[k] >= m.clips)
      throw f.error("/captions/motion", "index " + std::to_string(m.motion[k]) +
                                            " outside [0, ids = " + std::to_string(m.clips) + ")")
          .row(k);
  return m;
}

}  // namespace mg
