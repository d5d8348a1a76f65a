#include "tests/trainer_vqvae/vqvae_test_util.h"

#include <fstream>
#include <sstream>

#include "dataprep/npy/npy.h"
#include "tests/common/test_env.h"

namespace mg::test {

MotionsFile fixture_motions() {
  MotionsFile m;
  m.dataset = "humanml3d";
  m.stats = "dataset";
  const char* clips[] = {"humanml3d/new_joint_vecs/012314.npy",
                         "humanml3d_early_2022/new_joint_vecs/000000.npy", "momask/000612.npy"};
  const char* ids[] = {"012314", "000000", "000612"};
  m.offsets.push_back(0);
  for (int i = 0; i < 3; ++i) {
    std::vector<int64_t> shape;
    std::vector<float> f = read_npy_f32(fixture(clips[i]), &shape);
    m.ids.push_back(ids[i]);
    m.features.insert(m.features.end(), f.begin(), f.end());
    m.offsets.push_back(m.offsets.back() + shape[0]);
  }
  m.mean = m.mean_dataset = read_npy_f32(fixture("humanml3d/Mean.npy"));
  m.std = m.std_dataset = read_npy_f32(fixture("humanml3d/Std.npy"));
  m.mean_meta = read_npy_f32(fixture("t2m_evaluator_meta/t2m_mean.npy"));
  m.std_meta = read_npy_f32(fixture("t2m_evaluator_meta/t2m_std.npy"));
  for (const char* s : {"train", "val", "test"}) m.splits[s] = {0, 1, 2};
  return m;
}

std::string metrics_without_rate(const std::string& path) {
  std::istringstream in(read_bytes(path));
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
    if (cols.size() > 7) cols[7] = "-";
    for (const auto& c : cols) out += c + ",";
    out += "\n";
  }
  return out;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace mg::test
