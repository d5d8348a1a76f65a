#pragma once
// `vqvae: — VQ-VAE model and its training (issue 3)
#include <string>
#include <vector>

namespace mg {

struct VqvaeOptions {
};

}  // namespace mg
