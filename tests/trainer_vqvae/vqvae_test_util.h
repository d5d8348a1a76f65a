#pragma once
// Helpers of the VQ-VAE tests: tiny model sizes, motions.h5 files built from the real
// fixture clips, the raw bytes of safetensors files, and metrics.csv compared across a
// resume.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/motions_file.h"
#include "trainer/vqvae/vqvae_options.h"

namespace mg::test {

// A model small enough for unit tests (a few thousand parameters), same structure.
inline VqvaeModelOptions tiny_model() {
  VqvaeModelOptions o;
  o.nb_code = 16;
  o.code_dim = 8;
  o.width = 12;
  o.depth = 3;
  return o;
}

// motions.h5 content from the three HumanML3D fixture clips (012314, early-2022 000000,
// momask 000612), normalized with the dataset Mean/Std (the meta files weigh the root
// channels 25x, which a tiny model cannot fit in a short test). Every clip is in train, val
// and test (the tests check fitting, not generalisation).
MotionsFile fixture_motions();

// metrics.csv with windows_per_s (column 8, wall-clock) blanked: what a resumed run must
// reproduce bit for bit.
std::string metrics_without_rate(const std::string& path);

// Writes `bytes` to `path` verbatim.
void write_bytes(const std::string& path, const std::string& bytes);
std::string read_bytes(const std::string& path);

}  // namespace mg::test
