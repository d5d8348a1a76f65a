// motions.h5 schema (layout in motions_file.h): validated write, checked read.
#include "dataprep/h5/motions_file.h"

#include <algorithm>

#include "core/build_info.h"
#include "core/error.h"
#include "core/json.h"
#include "dataprep/h5/h5io.h"
#include "dataprep/layout/split_lists.h"

namespace mg {

namespace {

constexpr const char* kMotionsFormat = "motiongpt.motions";
constexpr int64_t kMotionsVersion = 1;

// The writer's own invariants: a violation is our bug, not the user's input.
void check_consistent(const MotionsFile& m) {
  auto fail = [](const std::string& what) { throw internal_error("write_motions: " + what); };
  const int64_t n = m.clips(), d = m.feature_dim;
  if (d <= 0) fail("feature_dim must be positive");
  if (int64_t(m.offsets.size()) != n + 1) fail("offsets must have ids+1 entries");
  if (m.offsets[0] != 0) fail("offsets[0] must be 0");
  for (int64_t i = 0; i < n; ++i)
    if (m.offsets[i + 1] < m.offsets[i]) fail("offsets must be non-decreasing");
  if (int64_t(m.features.size()) != m.offsets[n] * d) fail("features must be offsets[N] x D");
  for (const auto* v : {&m.mean, &m.std, &m.mean_dataset, &m.std_dataset, &m.mean_meta, &m.std_meta})
    if (int64_t(v->size()) != d) fail("every statistics vector must have D entries");
  const size_t c = m.caption_text.size();
  if (m.caption_tokens.size() != c || m.caption_motion.size() != c ||
      m.caption_start.size() != c || m.caption_end.size() != c)
    fail("caption columns must have equal lengths");
  for (int32_t k : m.caption_motion)
    if (k < 0 || k >= n) fail("caption motion index out of range");
  for (const auto& [name, idx] : m.splits)
    for (int32_t k : idx)
      if (k < 0 || k >= n) fail("split " + name + " index out of range");
}

std::string inputs_json(const std::map<std::string, std::string>& inputs) {
  Json o = Json::object();
  for (const auto& [path, sha] : inputs) o[path] = Json(sha);
  return o.dump();
}

void write_body(H5File& f, const MotionsFile& m) {
  f.set_attr("/", "format", kMotionsFormat);
  f.set_attr("/", "version", kMotionsVersion);
  f.set_attr("/", "dataset", m.dataset);
  f.set_attr("/", "fps", m.fps);
  f.set_attr("/", "joints", int64_t(m.joints));
  f.set_attr("/", "feature_dim", int64_t(m.feature_dim));
  f.set_attr("/", "stats", m.stats);
  f.set_attr("/", "inputs_sha256", inputs_json(m.inputs_sha256));
  f.set_attr("/", "config", m.config_yaml);
  f.set_attr("/", "motiongpt_version", build_version());
  f.write_strings("/ids", m.ids);
  f.write("/features", m.features, {m.offsets.back(), int64_t(m.feature_dim)});
  f.write("/offsets", m.offsets);
  f.write("/mean", m.mean);
  f.write("/std", m.std);
  f.write("/mean_dataset", m.mean_dataset);
  f.write("/std_dataset", m.std_dataset);
  f.write("/mean_meta", m.mean_meta);
  f.write("/std_meta", m.std_meta);
  f.write_strings("/captions/text", m.caption_text);
  f.write_strings("/captions/tokens", m.caption_tokens);
  f.write("/captions/motion", m.caption_motion);
  f.write("/captions/start", m.caption_start);
  f.write("/captions/end", m.caption_end);
  f.create_group("/splits");
  for (const std::string& name : split_names())
    if (!m.splits.count(name)) f.write("/splits/" + name, std::vector<int32_t>{});
  for (const auto& [name, idx] : m.splits) f.write("/splits/" + name, idx);
}

void read_header(const H5File& f, MotionsFile& m) {
  std::string format = f.attr_string("/", "format");
  if (format != kMotionsFormat)
    throw f.error("@format", "expected \"" + std::string(kMotionsFormat) + "\", got \"" + format + "\"")
        .hint("this is not a motions.h5 file");
  int64_t version = f.attr_int("/", "version");
  if (version != kMotionsVersion)
    throw f.error("@version", "expected " + std::to_string(kMotionsVersion) + ", got " + std::to_string(version))
        .hint("re-run `motiongpt prepare` with this build");
  m.dataset = f.attr_string("/", "dataset");
  m.fps = f.attr_double("/", "fps");
  m.joints = int(f.attr_int("/", "joints"));
  m.feature_dim = int(f.attr_int("/", "feature_dim"));
  m.stats = f.attr_string("/", "stats");
  m.config_yaml = f.attr_string("/", "config");
  if (m.feature_dim != 12 * m.joints - 1)
    throw f.error("@feature_dim", "expected 12*joints-1 = " + std::to_string(12 * m.joints - 1) +
                                      ", got " + std::to_string(m.feature_dim));
  if (!(m.fps > 0)) throw f.error("@fps", "must be positive");
  Json inputs = Json::parse(f.attr_string("/", "inputs_sha256"), f.display() + ": @inputs_sha256");
  for (const auto& [path, sha] : inputs.as_object("inputs_sha256"))
    m.inputs_sha256[path] = sha.as_string("inputs_sha256." + path);
}

void check_offsets(const H5File& f, const MotionsFile& m) {
  if (m.offsets[0] != 0) throw f.error("/offsets", "must start at 0, got " + std::to_string(m.offsets[0]));
  for (int64_t i = 0; i < m.clips(); ++i)
    if (m.offsets[i + 1] < m.offsets[i])
      throw f.error("/offsets", "decreases (" + std::to_string(m.offsets[i]) + " -> " +
                                    std::to_string(m.offsets[i + 1]) + ")").row(i + 1);
}

void check_indices(const H5File& f, const std::string& field, const std::vector<int32_t>& idx,
                   int64_t n) {
  for (size_t k = 0; k < idx.size(); ++k)
    if (idx[k] < 0 || idx[k] >= n)
      throw f.error(field, "index " + std::to_string(idx[k]) + " outside [0, ids = " +
                               std::to_string(n) + ")").row(int64_t(k));
}

void read_captions(const H5File& f, MotionsFile& m) {
  m.caption_text = f.read_strings("/captions/text");
  const int64_t c = int64_t(m.caption_text.size());
  m.caption_tokens = f.read_strings("/captions/tokens", c, "captions");
  m.caption_motion = f.read_1d<int32_t>("/captions/motion", c, "captions");
  m.caption_start = f.read_1d<double>("/captions/start", c, "captions");
  m.caption_end = f.read_1d<double>("/captions/end", c, "captions");
  check_indices(f, "/captions/motion", m.caption_motion, m.clips());
}

// Everything but /features.
MotionsFile read_index(const H5File& f) {
  MotionsFile m;
  read_header(f, m);
  m.ids = f.read_strings("/ids");
  const int64_t n = m.clips(), d = m.feature_dim;
  m.offsets = f.read_1d<int64_t>("/offsets", n + 1, "ids+1");
  check_offsets(f, m);
  m.mean = f.read_1d<float>("/mean", d, "feature_dim");
  m.std = f.read_1d<float>("/std", d, "feature_dim");
  m.mean_dataset = f.read_1d<float>("/mean_dataset", d, "feature_dim");
  m.std_dataset = f.read_1d<float>("/std_dataset", d, "feature_dim");
  m.mean_meta = f.read_1d<float>("/mean_meta", d, "feature_dim");
  m.std_meta = f.read_1d<float>("/std_meta", d, "feature_dim");
  read_captions(f, m);
  for (const std::string& name : f.list("/splits")) {
    m.splits[name] = f.read_1d<int32_t>("/splits/" + name);
    check_indices(f, "/splits/" + name, m.splits[name], n);
  }
  for (const std::string& name : split_names())
    if (!m.splits.count(name)) throw f.error("/splits/" + name, "missing dataset");
  return m;
}

void check_features_shape(const H5File& f, const MotionsFile& m) {
  const std::vector<int64_t> shape = f.shape("/features");
  if (shape.size() != 2 || shape[0] != m.offsets.back() || shape[1] != m.feature_dim)
    throw f.error("/features", "expected (" + std::to_string(m.offsets.back()) + ", " +
                                   std::to_string(m.feature_dim) + ") = (offsets[N], feature_dim)");
}

}  // namespace

void write_motions(const std::string& path, const MotionsFile& m) {
  check_consistent(m);
  write_h5_atomically(path, [&](H5File& h) { write_body(h, m); });
}

MotionsFile read_motions(const std::string& path) {
  H5File f = H5File::open(path);
  MotionsFile m = read_index(f);
  m.features = f.read_2d<float>("/features", m.offsets.back(), m.feature_dim, nullptr, "offsets[N]");
  return m;
}

MotionsFile read_motions_index(const std::string& path) {
  H5File f = H5File::open(path);
  MotionsFile m = read_index(f);
  check_features_shape(f, m);
  return m;
}

MotionRowsReader::MotionRowsReader(const std::string& path, const MotionsFile& index)
    : file_(std::make_unique<H5File>(H5File::open(path))), index_(index) {
  check_features_shape(*file_, index);
}

MotionRowsReader::~MotionRowsReader() = default;

std::vector<float> MotionRowsReader::rows(int64_t clip, int64_t start, int64_t count) const {
  if (clip < 0 || clip >= index_.clips() || start < 0 || count < 0 || start + count > index_.rows(clip))
    throw internal_error("MotionRowsReader: rows [" + std::to_string(start) + ", +" + std::to_string(count) +
                         ") of clip " + std::to_string(clip) + " are outside it");
  return file_->read_rows<float>("/features", index_.offsets[size_t(clip)] + start, count);
}

std::vector<float> MotionRowsReader::clip(int64_t c) const { return rows(c, 0, index_.rows(c)); }

MotionClip read_motion_clip(const std::string& path, const std::string& id) {
  H5File f = H5File::open(path);
  MotionsFile header;
  read_header(f, header);
  std::vector<std::string> ids = f.read_strings("/ids");
  auto it = std::find(ids.begin(), ids.end(), id);
  if (it == ids.end())
    throw f.error("/ids", "no clip '" + id + "' among " + std::to_string(ids.size()) + " clips");
  const int64_t i = int64_t(it - ids.begin());
  std::vector<int64_t> span = f.read_rows<int64_t>("/offsets", i, 2);
  if (span[1] < span[0]) throw f.error("/offsets", "decreases").row(i + 1);
  MotionClip c{id, header.dataset, header.fps, header.joints, header.feature_dim, span[1] - span[0], {}};
  std::vector<int64_t> shape = f.shape("/features");
  if (shape.size() != 2 || shape[1] != c.feature_dim)
    throw f.error("/features", "expected (rows, " + std::to_string(c.feature_dim) + ")");
  c.features = f.read_rows<float>("/features", span[0], c.rows);
  return c;
}

}  // namespace mg
