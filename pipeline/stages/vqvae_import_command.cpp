#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/vqvae/vqvae_import.h"

namespace mg {

Stage make_vqvae_import_command() {
  Stage s;
  s.name = "vqvae-import";
  s.summary = "check and install a converted T2M-GPT / MotionGPT VQ-VAE (safetensors)";
  s.usage =
      "motiongpt vqvae-import [CONFIG] --weights FILE.safetensors\n"
      "FILE holds the reference state dict names (vqvae.encoder.model.0.weight, ...,\n"
      "vqvae.quantizer.codebook; convert the PyTorch pickle once offline). Every name and\n"
      "shape is checked against vqvae.model; missing, unexpected and mis-shaped tensors\n"
      "are all reported. On success the weights are written to vqvae.weights (or\n"
      "--output), where tokenize and decode read them.";
  s.writes_work_dir = true;
  s.flags = {{"weights", "converted VQ-VAE safetensors", true, ""},
             {"output", "destination (default: vqvae.weights under run.work_dir)", true, ""}};
  s.run = [](const Config& c, const StageArgs& a) {
    if (!a.has("weights"))
      throw bad_input("missing --weights FILE").field("vqvae-import")
          .hint("motiongpt vqvae-import [CONFIG] --weights FILE.safetensors");
    const std::string dest = a.get("output").empty() ? c.in_work_dir(c.vqvae.weights) : a.get("output");
    const auto parent = std::filesystem::path(dest).parent_path();
    if (!parent.empty()) make_dirs(parent.string());
    ImportReport r = import_vqvae(a.get("weights"), dest, c.vqvae.model);
    spdlog::info("vqvae-import: {} tensors, {} parameters, feature dim {}: OK -> {}", r.tensors,
                 r.parameters, r.feature_dim, dest);
    return 0;
  };
  return s;
}

}  // namespace mg
