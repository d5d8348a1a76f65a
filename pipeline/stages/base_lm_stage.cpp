#include <spdlog/spdlog.h>

#include "core/error.h"
#include "dataprep/instruct/answer_layout.h"
#include "pipeline/stages/mpi_launch.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/base_lm/base_lm.h"

namespace mg {
namespace {
std::string tokenizer_source(const Config& c) {
  return c.in_work_dir(c.base_lm.tokenizer.empty() ? c.instruct.tokenizer : c.base_lm.tokenizer);
}
BaseLmInputs inputs_of(const Config& c) {
  return {tokenizer_source(c), c.in_work_dir(c.base_lm.motions.empty() ? c.data.output : c.base_lm.motions),
          c.in_work_dir(c.base_lm.codes.empty() ? c.tokenize.output : c.base_lm.codes),
          AnswerLayouts(c.instruct).any_key_list()};
}
}  // namespace

Stage make_base_lm_stage() {
  Stage s;
  s.name = "base-lm";
  s.summary = "demo only: a small LLaMA (HF layout) around the trained tokenizer, random or pretrained";
  s.usage =
      "With base_lm.create: writes config.json, model.safetensors and tokenizer.model into\n"
      "model.dir. With base_lm.pretrain_steps it first pretrains the small model as a plain\n"
      "language model on the train split's captions and code lists (never a caption with\n"
      "its codes, never the instruction template). No weights ship with the project and\n"
      "nothing is downloaded; with a real LLaMA, leave base_lm.create off and point\n"
      "model.dir at it. With base_lm.ranks > 1 the pretraining is data-parallel under\n"
      "mpirun, like finetune.";
  s.in_pipeline = true;
  s.sections = {"base_lm", "model", "instruct.key_answer"};  // the last decides the runs documents
  s.excluded_keys = {"base_lm.mpirun"};  // base_lm.ranks stays: it decides the sums' rounding
  s.inputs = [](const Config& c) {
    if (!c.base_lm.create) return std::vector<std::string>{};
    const BaseLmInputs in = inputs_of(c);
    if (c.base_lm.pretrain_steps == 0) return std::vector<std::string>{in.tokenizer};
    return std::vector<std::string>{in.tokenizer, in.motions, in.codes};
  };
  s.outputs = [](const Config& c) {
    return c.base_lm.create ? std::vector<std::string>{c.in_work_dir(c.model.dir) + "/model.safetensors"}
                            : std::vector<std::string>{};
  };
  s.run = [](const Config& c, const StageArgs&) {
    const std::string dir = c.in_work_dir(c.model.dir);
    if (!c.base_lm.create) {
      spdlog::info("base-lm: base_lm.create is off; using the model in {}", dir);
      return kExitOk;
    }
    // Pretraining is data-parallel like finetune; the ranks' config goes beside the logs,
    // not into the model's folder.
    const int ranks = c.base_lm.pretrain_steps > 0 ? c.base_lm.ranks : 1;
    const RankLaunch launch{"base-lm", ranks, c.base_lm.mpirun, "base_lm.mpirun",
                            c.in_work_dir("logs/base-lm.config.yaml"), {}};
    return run_on_ranks(c, launch, [&](Communicator& comm) {
      const uint64_t seed = uint64_t(c.base_lm.seed > 0 ? c.base_lm.seed : c.run.seed);
      const BaseLmReport r = create_base_lm(dir, inputs_of(c), c.base_lm, seed, comm);
      if (comm.is_root())
        spdlog::info("base-lm: LLaMA with {} parameters, vocab {} in {}", r.parameters, r.vocab_size, dir);
      return kExitOk;
    });
  };
  return s;
}

}  // namespace mg
