#include "dataprep/motion/feature_layout.h"

#include <string>

#include "core/error.h"

namespace mg {

FeatureLayout FeatureLayout::for_joints(int joints) {
  FeatureLayout l;
  l.joints = joints;
  l.dim = 12 * joints - 1;
  l.ric = 4;
  l.rot = 4 + 3 * (joints - 1);
  l.vel = 4 + 9 * (joints - 1);
  l.contacts = l.vel + 3 * joints;
  return l;
}

FeatureLayout FeatureLayout::for_dim(int dim) {
  if (dim < 23 || (dim + 1) % 12 != 0)
    throw bad_input("feature width " + std::to_string(dim) +
                    " is not 12*J - 1 for a joint count J >= 2")
        .hint("HumanML3D rows have 263 columns, KIT-ML rows 251");
  return for_joints((dim + 1) / 12);
}

}  // namespace mg
