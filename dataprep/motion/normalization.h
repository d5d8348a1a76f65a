#pragma once
// Feature normalization (docs/motion-representation.md#statistics): z = (x - mean)/std
// and x = z*std + mean, computed in double and stored as float32 as upstream does.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {


// Checks that `mean` / `std` have `dim` finite entries and std > 0; throws mg::Error
// (BadInput) naming `source` and the field ("/mean", "/std") otherwise.
void check_stats(const std::vector<float>& mean, const std::vector<float>& std, int dim,
                 const std::string& source, const std::string& mean_field = "/mean",
                 const std::string& std_field = "/std");
// In place over rows x dim values.
void normalize_rows(float* x, int64_t rows, int dim, const std::vector<float>& mean,
                    const std::vector<float>& std);
void denormalize_rows(float* x, int64_t rows, int dim, const std::vector<float>& mean,
                      const std::vector<float>& std);
// Mean Euclidean distance between two (rows, J, 3) joint arrays (metres for HumanML3D).
double mpjpe(const std::vector<float>& a, const std::vector<float>& b);

}  // namespace mg
