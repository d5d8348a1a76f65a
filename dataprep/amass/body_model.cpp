// SMPL-H model.npz -> BodyModel (body_model.h).
#include "dataprep/amass/body_model.h"

#include <cmath>

#include "core/error.h"
#include "dataprep/npy/npz.h"

namespace mg {
namespace {

constexpr int kSmplhJoints = 52;

std::string shape_text(const std::vector<int64_t>& s) {
  std::string t = "(";
  for (size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + (s.size() == 1 ? ",)" : ")");
}

[[noreturn]] void bad_shape(const NpzArchive& z, const std::string& key, const NpyArray& a,
                            const std::string& want) {
  throw bad_input("shape " + shape_text(a.shape) + ", expected " + want).file(z.label(key)).field("shape");
}

void require_finite(const NpzArchive& z, const std::string& key, const std::vector<double>& v) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw bad_input("NaN/Inf at element " + std::to_string(i)).file(z.label(key)).field("data");
}

}  // namespace

BodyModel load_body_model(const std::string& path) {
  NpzArchive z(path);
  BodyModel m;
  m.path = path;
  NpyArray vt = z.read_real("v_template", "the template mesh (metres)");
  if (vt.shape.size() != 2 || vt.shape[1] != 3 || vt.shape[0] < 1) bad_shape(z, "v_template", vt, "(V, 3)");
  m.vertices = int(vt.shape[0]);
  const std::string V = std::to_string(m.vertices);
  NpyArray sd = z.read_real("shapedirs", "the shape blend shapes");
  if (sd.shape.size() != 3 || sd.shape[0] != m.vertices || sd.shape[1] != 3 || sd.shape[2] < kBodyBetas)
    bad_shape(z, "shapedirs", sd, "(" + V + ", 3, S) with S >= " + std::to_string(kBodyBetas));
  m.shape_dims = int(sd.shape[2]);
  NpyArray jr = z.read_real("J_regressor", "the joint regressor");
  if (jr.shape.size() != 2 || jr.shape[0] != kSmplhJoints || jr.shape[1] != m.vertices)
    bad_shape(z, "J_regressor", jr, "(52, " + V + ") (SMPL-H: 52 joints; a dense array)");
  m.joints = kSmplhJoints;
  NpyArray kt = z.read("kintree_table");
  if (kt.dtype[1] == 'f') throw bad_input("kintree_table must hold integers, got dtype " + kt.dtype)
      .file(z.label("kintree_table")).field("dtype");
  if (kt.shape.size() != 2 || kt.shape[0] != 2 || kt.shape[1] != m.joints)
    bad_shape(z, "kintree_table", kt, "(2, 52)");
  m.parents.assign(size_t(m.joints), -1);
  for (int j = 1; j < m.joints; ++j) {
    const double p = kt.data[size_t(j)];
    if (!(p >= 0 && p < j))
      throw bad_input("joint " + std::to_string(j) + " has parent " + std::to_string(int64_t(p)) +
                      ": parents must precede their children").file(z.label("kintree_table")).field("data");
    m.parents[size_t(j)] = int(p);
  }
  require_finite(z, "v_template", vt.data);
  require_finite(z, "shapedirs", sd.data);
  require_finite(z, "J_regressor", jr.data);
  m.v_template = std::move(vt.data);
  m.shapedirs = std::move(sd.data);
  m.j_regressor = std::move(jr.data);
  return m;
}

std::vector<double> shaped_rest_joints(const BodyModel& m, const std::vector<double>& betas) {
  const int S = m.shape_dims, B = std::min<int>(kBodyBetas, int(betas.size()));
  std::vector<double> shaped(m.v_template);
  for (int v = 0; v < m.vertices; ++v)
    for (int k = 0; k < 3; ++k) {
      const double* dir = &m.shapedirs[(size_t(v) * 3 + size_t(k)) * size_t(S)];
      double d = 0;
      for (int b = 0; b < B; ++b) d += dir[b] * betas[size_t(b)];
      shaped[size_t(v) * 3 + size_t(k)] += d;
    }
  std::vector<double> joints(size_t(m.joints) * 3, 0.0);
  for (int j = 0; j < m.joints; ++j) {
    const double* w = &m.j_regressor[size_t(j) * size_t(m.vertices)];
    for (int v = 0; v < m.vertices; ++v)
      if (w[v] != 0)
        for (int k = 0; k < 3; ++k) joints[size_t(j) * 3 + size_t(k)] += w[v] * shaped[size_t(v) * 3 + size_t(k)];
  }
  return joints;
}

}  // namespace mg
