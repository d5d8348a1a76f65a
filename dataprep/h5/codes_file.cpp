// codes.h5 schema (layout in codes_file.h): validated write, checked read.
#include "dataprep/h5/codes_file.h"

#include "core/build_info.h"
#include "core/error.h"
#include "dataprep/h5/h5io.h"
#include "dataprep/layout/split_lists.h"

namespace mg {
namespace {

constexpr const char* kCodesFormat = "motiongpt.codes";
constexpr int64_t kCodesVersion = 1;

// The writer's own invariants: a violation is our bug, not the user's input.
void check_consistent(const CodesFile& c) {
  auto fail = [](const std::string& what) { throw internal_error("write_codes: " + what); };
  const int64_t n = c.sequences();
  if (c.codebook_size < 1 || c.codebook_size > 32768) fail("codebook_size must be in [1, 32768]");
  if (c.downsample < 1) fail("downsample must be positive");
  if (int64_t(c.motion.size()) != n || int64_t(c.start.size()) != n) fail("motion/start need one entry per id");
  if (int64_t(c.offsets.size()) != n + 1 || c.offsets[0] != 0) fail("offsets must have ids+1 entries from 0");
  for (int64_t i = 0; i < n; ++i)
    if (c.offsets[i + 1] < c.offsets[i]) fail("offsets must be non-decreasing");
  if (int64_t(c.codes.size()) != c.offsets[n]) fail("codes must have offsets[N] entries");
  for (int16_t v : c.codes)
    if (v < 0 || v >= c.codebook_size) fail("code outside [0, codebook_size)");
  for (const auto& [name, idx] : c.splits)
    for (int32_t k : idx)
      if (k < 0 || k >= n) fail("split " + name + " index out of range");
}

void write_body(H5File& f, const CodesFile& c) {
  f.set_attr("/", "format", kCodesFormat);
  f.set_attr("/", "version", kCodesVersion);
  f.set_attr("/", "codebook_size", int64_t(c.codebook_size));
  f.set_attr("/", "downsample", int64_t(c.downsample));
  f.set_attr("/", "vqvae_sha256", c.vqvae_sha256);
  f.set_attr("/", "motions_sha256", c.motions_sha256);
  f.set_attr("/", "config", c.config_yaml);
  f.set_attr("/", "motiongpt_version", build_version());
  f.write_strings("/ids", c.ids);
  f.write("/motion", c.motion);
  f.write("/start", c.start);
  f.write("/codes", c.codes);
  f.write("/offsets", c.offsets);
  f.create_group("/splits");
  for (const std::string& name : split_names())
    if (!c.splits.count(name)) f.write("/splits/" + name, std::vector<int32_t>{});
  for (const auto& [name, idx] : c.splits) f.write("/splits/" + name, idx);
}

void read_header(const H5File& f, CodesFile& c) {
  const std::string format = f.attr_string("/", "format");
  if (format != kCodesFormat)
    throw f.error("@format", "expected \"" + std::string(kCodesFormat) + "\", got \"" + format + "\"")
        .hint("this is not a codes.h5 file");
  const int64_t version = f.attr_int("/", "version");
  if (version != kCodesVersion)
    throw f.error("@version", "expected " + std::to_string(kCodesVersion) + ", got " + std::to_string(version))
        .hint("re-run `motiongpt tokenize` with this build");
  const int64_t k = f.attr_int("/", "codebook_size"), d = f.attr_int("/", "downsample");
  if (k < 1 || k > 32768) throw f.error("@codebook_size", "must be in [1, 32768], got " + std::to_string(k));
  if (d < 1) throw f.error("@downsample", "must be positive, got " + std::to_string(d));
  c.codebook_size = int(k);
  c.downsample = int(d);
  c.vqvae_sha256 = f.attr_string("/", "vqvae_sha256");
  c.motions_sha256 = f.attr_string("/", "motions_sha256");
  c.config_yaml = f.attr_string("/", "config");
}

void check_body(const H5File& f, const CodesFile& c) {
  const int64_t n = c.sequences();
  if (c.offsets[0] != 0) throw f.error("/offsets", "must start at 0, got " + std::to_string(c.offsets[0]));
  for (int64_t i = 0; i < n; ++i)
    if (c.offsets[i + 1] < c.offsets[i])
      throw f.error("/offsets", "decreases (" + std::to_string(c.offsets[i]) + " -> " +
                                    std::to_string(c.offsets[i + 1]) + ")").row(i + 1);
  for (size_t i = 0; i < c.codes.size(); ++i)
    if (c.codes[i] < 0 || c.codes[i] >= c.codebook_size)
      throw f.error("/codes", "code " + std::to_string(c.codes[i]) + " outside [0, codebook_size = " +
                                  std::to_string(c.codebook_size) + ")").row(int64_t(i));
  for (size_t i = 0; i < c.start.size(); ++i)
    if (c.start[i] < 0) throw f.error("/start", "negative start row").row(int64_t(i));
}

}  // namespace

void write_codes(const std::string& path, const CodesFile& c) {
  check_consistent(c);
  write_h5_atomically(path, [&](H5File& h) { write_body(h, c); });
}

CodesFile read_codes(const std::string& path) {
  H5File f = H5File::open(path);
  CodesFile c;
  read_header(f, c);
  c.ids = f.read_strings("/ids");
  const int64_t n = c.sequences();
  c.motion = f.read_1d<int32_t>("/motion", n, "ids");
  c.start = f.read_1d<int32_t>("/start", n, "ids");
  c.offsets = f.read_1d<int64_t>("/offsets", n + 1, "ids+1");
  c.codes = f.read_1d<int16_t>("/codes", c.offsets.back(), "offsets[N]");
  check_body(f, c);
  for (const std::string& name : f.list("/splits")) {
    auto& idx = c.splits[name];
    idx = f.read_1d<int32_t>("/splits/" + name);
    for (size_t k = 0; k < idx.size(); ++k)
      if (idx[k] < 0 || idx[k] >= n)
        throw f.error("/splits/" + name, "index " + std::to_string(idx[k]) + " outside [0, ids = " +
                                             std::to_string(n) + ")").row(int64_t(k));
  }
  for (const std::string& name : split_names())
    if (!c.splits.count(name)) throw f.error("/splits/" + name, "missing dataset");
  return c;
}

}  // namespace mg
