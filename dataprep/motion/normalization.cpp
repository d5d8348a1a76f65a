#include "dataprep/motion/normalization.h"

#include <cmath>

#include "core/error.h"

namespace mg {

void check_stats(const std::vector<float>& mean, const std::vector<float>& std, int dim,
                 const std::string& source, const std::string& mean_field,
                 const std::string& std_field) {
  if (int(mean.size()) != dim)
    throw bad_input("expected " + std::to_string(dim) + " values, got " + std::to_string(mean.size()))
        .file(source).field(mean_field).hint("the Mean of the features is missing or has the wrong size");
  if (int(std.size()) != dim)
    throw bad_input("expected " + std::to_string(dim) + " values, got " + std::to_string(std.size()))
        .file(source).field(std_field).hint("the Std of the features is missing or has the wrong size");
  for (int i = 0; i < dim; ++i) {
    if (!std::isfinite(mean[i])) throw bad_input("not a finite number").file(source).field(mean_field).row(i);
    if (!(std::isfinite(std[i]) && std[i] > 0))
      throw bad_input("must be a positive finite number, got " + std::to_string(std[i]))
          .file(source).field(std_field).row(i);
  }
}

void normalize_rows(float* x, int64_t rows, int dim, const std::vector<float>& mean,
                    const std::vector<float>& std) {
  for (int64_t r = 0; r < rows; ++r)
    for (int j = 0; j < dim; ++j) {
      float& v = x[r * dim + j];
      v = float((double(v) - double(mean[j])) / double(std[j]));
    }
}

void denormalize_rows(float* x, int64_t rows, int dim, const std::vector<float>& mean,
                      const std::vector<float>& std) {
  for (int64_t r = 0; r < rows; ++r)
    for (int j = 0; j < dim; ++j) {
      float& v = x[r * dim + j];
      v = float(double(v) * double(std[j]) + double(mean[j]));
    }
}

double mpjpe(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size() || a.size() % 3 != 0) throw internal_error("mpjpe: joint arrays differ in size");
  double sum = 0;
  const size_t n = a.size() / 3;
  for (size_t i = 0; i < n; ++i) {
    const double dx = a[3 * i] - b[3 * i], dy = a[3 * i + 1] - b[3 * i + 1], dz = a[3 * i + 2] - b[3 * i + 2];
    sum += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return n ? sum / double(n) : 0.0;
}

}  // namespace mg
