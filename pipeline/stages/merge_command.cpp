#include "pipeline/stages/stage_list.h"
#include "trainer/llama/merge_adapter.h"

namespace mg {

Stage make_merge_command() {
  Stage s;
  s.name = "merge";
  s.summary = "base LLaMA + LoRA adapter -> one Hugging Face folder with the adapter merged in";
  s.usage =
      "Writes model.dir with the adapter merged into its weights (W + alpha/r * B A) as a\n"
      "Hugging Face folder: config.json, model.safetensors (sharded like the base when the\n"
      "base is sharded, in the base's dtype) and tokenizer.model. Any LLaMA loader reads it\n"
      "without PEFT. The output folder must not exist yet.";
  s.flags = {{"adapter", "PEFT adapter folder (default <work_dir>/<finetune.output>/adapter)", true, ""},
             {"output", "merged model folder (default <work_dir>/<finetune.output>/merged)", true, ""}};
  s.run = [](const Config& c, const StageArgs& a) {
    MergeJob job;
    job.model = c.model;
    job.model.dir = c.in_work_dir(c.model.dir);
    if (!c.model.tokenizer.empty()) job.model.tokenizer = c.in_work_dir(c.model.tokenizer);
    job.adapter_dir = a.has("adapter") ? a.get("adapter") : c.in_work_dir(c.finetune.output + "/adapter");
    job.output_dir = a.has("output") ? a.get("output") : c.in_work_dir(c.finetune.output + "/merged");
    job.device = c.run.device;
    const MergeResult r = merge_adapter(job);
    spdlog::info("merge: {} + {} -> {} ({} tensors, {} file(s), {})", job.model.dir, job.adapter_dir,
                 job.output_dir, r.tensors, r.files, r.dtype);
    return 0;
  };
  return s;
}

}  // namespace mg
