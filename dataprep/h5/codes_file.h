#pragma once
// codes.h5 (written by `tokenize`, read by instruct, generate, evaluate). Version 1:
//   attrs  format="motiongpt.codes", version=1, codebook_size, downsample,
//          vqvae_sha256, motions_sha256, config, motiongpt_version (the build that
//          wrote it, core/build_info.h)
//   /ids      (N) vlen utf-8 — the motion ids of motions.h5 (a crop gets "<id>#crop<k>")
//   /motion   (N) int32 index of the source clip in motions.h5 /ids
//   /start    (N) int32 first feature row of the encoded window
//   /codes    (sumL) int16
//   /offsets  (N+1) int64
//   /splits/train, /splits/val, /splits/test   int32 indices into /ids
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mg {

struct CodesFile {
  int codebook_size = 512;
  int downsample = 4;
  std::string vqvae_sha256, motions_sha256, config_yaml;
  std::vector<std::string> ids;
  std::vector<int32_t> motion;   // (N) source clip in motions.h5
  std::vector<int32_t> start;    // (N) first feature row encoded
  std::vector<int16_t> codes;    // (sumL)
  std::vector<int64_t> offsets;  // (N+1)
  std::map<std::string, std::vector<int32_t>> splits;

  int64_t sequences() const { return int64_t(ids.size()); }
  int64_t length(int64_t i) const { return offsets[i + 1] - offsets[i]; }
};

void write_codes(const std::string& path, const CodesFile& c);   // atomic
CodesFile read_codes(const std::string& path);                   // validates; mg::Error

}  // namespace mg
