#include "trainer/vqvae/vqvae_import.h"

#include <torch/torch.h>

#include "core/sha256.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_weights.h"

namespace mg {

ImportReport import_vqvae(const std::string& source, const std::string& dest,
                          const VqvaeModelOptions& opts) {
  Vqvae model = load_vqvae(source, opts, torch::Device(torch::kCPU));  // strict check
  ImportReport r;
  r.feature_dim = model->feature_dim;
  r.sha256 = sha256_file(source);
  for (const auto& p : model->parameters()) r.parameters += p.numel();
  r.tensors = int64_t(vqvae_named_tensors(model).size());
  save_reference_weights(model, dest, {{"feature_dim", std::to_string(r.feature_dim)},
                                       {"nb_code", std::to_string(opts.nb_code)},
                                       {"imported_from", source},
                                       {"source_sha256", r.sha256}});
  return r;
}

}  // namespace mg
