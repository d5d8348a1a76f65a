#pragma once
// The whole configuration of a run: one typed struct per YAML section. Loading is strict
// (see binder.h); `dump()` gives the resolved YAML that `config show` prints and that is
// stored with every output.
#include <string>
#include <vector>

#include "dataprep/instruct/instruct_options.h"
#include "dataprep/prepare/prepare_options.h"
#include "pipeline/config/run_options.h"
#include "trainer/base_lm/base_lm_options.h"
#include "trainer/evaluate/evaluate_options.h"
#include "trainer/evaluator/evaluator_options.h"
#include "trainer/finetune/finetune_options.h"
#include "trainer/generate/generate_options.h"
#include "trainer/llama/lora_options.h"
#include "trainer/llama/model_options.h"
#include "trainer/vqvae/tokenize_options.h"
#include "trainer/vqvae/vqvae_options.h"

namespace mg {

struct Config {
  RunOptions run;
  PrepareOptions data;
  EvaluatorTrainOptions evaluator_train;
  VqvaeOptions vqvae;
  TokenizeOptions tokenize;
  InstructOptions instruct;
  ModelOptions model;
  BaseLmOptions base_lm;
  LoraOptions lora;
  FinetuneOptions finetune;
  GenerateOptions generate;
  EvaluateOptions evaluate;

  std::string source;  // where it was loaded from ("<embedded demo>" or a path)

  // Resolves a path of the config: absolute stays, otherwise relative to run.work_dir.
  std::string in_work_dir(const std::string& path) const;
};

// Loads FILE (or the embedded demo when `file` is empty), applies `--set` overrides,
// binds strictly. Throws mg::Error (exit 2) naming the key path on any problem.
Config load_config(const std::string& file, const std::vector<std::string>& overrides = {});
// Parses YAML text (used by load_config and by tests).
Config parse_config(const std::string& yaml_text, const std::string& source,
                    const std::vector<std::string>& overrides = {});

// Resolved YAML of the whole config, or of one section ("vqvae") when given.
std::string dump_config(const Config& c, const std::string& section = "");

// The result-deciding config text of `sections`: one "section.key: value" line per
// setting (values in YAML flow form; an entry of `sections` may name one key of a
// section, "instruct.key_answer"), leaving out every key of `excluded_keys`
// ("vqvae.train.log_every", or a whole sub-section such as "vqvae.train"). Options that
// cannot change a result (how often it is logged or saved, how it is launched) are
// excluded, so changing them leaves the text, and a stamp or resume fingerprint made of
// it, as it was; a resume refusal can quote the line that changed. An excluded key
// outside `sections` or not in the config is an internal error (a typo).
std::string result_config_text(const Config& c, const std::vector<std::string>& sections,
                               const std::vector<std::string>& excluded_keys);

// The text of configs/demo.yaml, compiled into the binary.
const std::string& embedded_demo_config();

}  // namespace mg
