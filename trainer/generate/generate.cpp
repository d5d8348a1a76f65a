#include "trainer/generate/generate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <set>

#include "core/error.h"
#include "core/random.h"
#include "core/strings.h"
#include "dataprep/instruct/prompt_template.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "trainer/generate/answer_parser.h"
#include "trainer/generate/code_grammar.h"
#include "trainer/generate/key_candidates.h"
#include "trainer/generate/sample_writer.h"
#include "trainer/generate/token_generator.h"
#include "trainer/llama/llama_model.h"
#include "trainer/llama/peft_adapter.h"
#include "trainer/vqvae/decode.h"

namespace mg {
namespace {

void validate(const std::vector<PromptSpec>& prompts, int64_t codebook) {
  if (prompts.empty()) throw bad_input("no prompts to generate");
  std::set<std::string> names;
  for (const auto& p : prompts) {
    if (task_has_caption(p.task) && p.text.empty()) throw bad_input("empty motion description").field(p.name);
    if (!task_has_caption(p.task) && !p.text.empty())
      throw bad_input(std::string("task ") + task_name(p.task) + " takes no motion description").field(p.name);
    if (!names.insert(p.name).second) throw bad_input("duplicate sample name").field(p.name);
    if (p.task != TaskKind::T2M && p.condition.empty())
      throw bad_input(std::string("task ") + task_name(p.task) + " needs condition codes").field(p.name);
    if (p.task == TaskKind::T2M && !p.condition.empty())
      throw bad_input("task t2m takes no condition codes").field(p.name);
    for (int64_t c : p.condition)
      if (c < 0 || c >= codebook)
        throw bad_input("condition code " + std::to_string(c) + " is outside the codebook (size " +
                        std::to_string(codebook) + ")").field(p.name);
  }
}

std::string prompt_text(const PromptSpec& p) {
  std::vector<int16_t> cond(p.condition.begin(), p.condition.end());
  return render_prompt(task_instruction(p.task), task_input(p.task, p.text, cond));
}

// A caption answer (m2t): its text, and the motion it describes as its codes.
SampleResult parse_caption(const PromptSpec& prompt, const GeneratedTokens& out, const Tokenizer& tokenizer) {
  SampleResult r;
  r.prompt = prompt;
  r.ended = out.ended;
  r.answer = trim(tokenizer.decode(std::vector<int>(out.tokens.begin(), out.tokens.end())));
  r.codes = prompt.condition;
  r.strict_ok = r.ended && !r.answer.empty();
  r.error = !r.ended ? "no EOS within generate.max_caption_tokens" : r.answer.empty() ? "empty caption" : "";
  return r;
}

// One answer's text and codes in time order; not yet decoded.
SampleResult parse_answer(const PromptSpec& prompt, const GeneratedTokens& out, const Tokenizer& tokenizer,
                          const GenerateJob& job) {
  if (task_answers_text(prompt.task)) return parse_caption(prompt, out, tokenizer);
  SampleResult r;
  r.prompt = prompt;
  r.ended = out.ended;
  r.answer = tokenizer.decode(std::vector<int>(out.tokens.begin(), out.tokens.end()));
  ParsedAnswer parsed = parse_code_answer(r.answer, job.vqvae.nb_code, job.layouts.of(prompt.task), job.opts.max_codes);
  r.strict_ok = parsed.strict_ok && r.ended;
  // A cut-off answer is reported as cut off first (a constrained one can fail only so;
  // its text may then end in a comma), with the parse failure after it.
  r.error = r.ended ? parsed.error
                    : "no EOS within max_new_tokens" + (parsed.strict_ok ? "" : " (" + parsed.error + ")");
  r.codes = std::move(parsed.codes);
  return r;
}

}  // namespace

struct MotionGenerator::Impl {
  const GenerateJob& job;
  Tokenizer tokenizer;
  std::shared_ptr<LlamaModel> model;
  std::unique_ptr<CodeGrammar> grammar;
  TokenGenerationOptions gen;
  MotionDecoder decoder;

  Impl(const GenerateJob& j, std::shared_ptr<LlamaModel> m)
      : job(j), tokenizer(tokenizer_path(j)), model(std::move(m)),
        decoder(j.vqvae_weights, j.vqvae, j.mean, j.std, j.device) {
    if (!model) {
      LoadedLlama lm = load_llama(job.model.dir, job.model, nullptr, job.device);
      if (!job.adapter.empty()) load_peft_adapter(job.adapter, *lm.model);
      model = lm.model;
    }
    if (tokenizer.vocab_size() != model->config().vocab_size)
      throw bad_input("tokenizer has " + std::to_string(tokenizer.vocab_size()) + " pieces, the model " +
                      std::to_string(model->config().vocab_size)).file(tokenizer_path(job));
    if (job.opts.constrained) {
      grammar = std::make_unique<CodeGrammar>(tokenizer, job.vqvae.nb_code, job.opts.max_codes);
      if (job.layouts.any_key_list() && !grammar->can_spell_keys_first())
        throw bad_input("the tokenizer has no piece holding ';': key-list answers can not be spelled")
            .file(tokenizer_path(job))
            .field("instruct.key_answer");
    }
    gen.sampling = {job.opts.temperature, job.opts.top_k, job.opts.top_p};
    gen.max_new_tokens = job.opts.max_new_tokens;
    gen.eos_id = tokenizer.eos_id();
    gen.slots = std::max<int64_t>(1, job.opts.batch_size);
  }

  static std::string tokenizer_path(const GenerateJob& j) {
    return j.model.tokenizer.empty() ? j.model.dir + "/tokenizer.model" : j.model.tokenizer;
  }
};

MotionGenerator::MotionGenerator(const GenerateJob& job) : impl_(std::make_unique<Impl>(job, nullptr)) {}
MotionGenerator::MotionGenerator(const GenerateJob& job, std::shared_ptr<LlamaModel> model)
    : impl_(std::make_unique<Impl>(job, std::move(model))) {}
MotionGenerator::~MotionGenerator() = default;

const MotionDecoder& MotionGenerator::decoder() const { return impl_->decoder; }

std::vector<SampleResult> MotionGenerator::generate(const std::vector<PromptSpec>& prompts,
                                                    Decoding decoding) const {
  const GenerateJob& job = impl_->job;
  validate(prompts, job.vqvae.nb_code);
  const bool was_training = impl_->model->is_training();
  impl_->model->eval();
  const Tokenizer& tokenizer = impl_->tokenizer;
  // Rows to decode: one per prompt, key_candidates per key prompt (candidate 0 on the
  // prompt's own stream, so one candidate is the plain answer).
  std::vector<size_t> first_row;
  std::vector<std::vector<int64_t>> ids;
  std::vector<uint64_t> seeds;
  TokenGenerationOptions gen = impl_->gen;
  for (const PromptSpec& p : prompts) {
    std::vector<int64_t> row = {tokenizer.bos_id()};
    for (int t : tokenizer.encode(prompt_text(p))) row.push_back(t);
    first_row.push_back(ids.size());
    const int64_t n = p.task == TaskKind::Key ? job.opts.key_candidates : 1;
    for (int64_t c = 0; c < n; ++c) {
      gen.grammar_start_of.push_back(CodeGrammar::start(job.layouts.of(p.task)));
      gen.max_new_tokens_of.push_back(task_answers_text(p.task) ? job.opts.max_caption_tokens : job.opts.max_new_tokens);
      gen.temperature_of.push_back(task_answers_text(p.task) ? job.opts.caption_temperature : job.opts.temperature);
      ids.push_back(row);
      seeds.push_back(c == 0 ? seed_for(job.seed, {p.seed_key}) : seed_for(job.seed, {p.seed_key, uint64_t(c)}));
    }
  }
  first_row.push_back(ids.size());
  // Continuous batching: batch_size rows decode at once, a finished row's slot goes to
  // the next prompt.
  const auto out = generate_tokens(*impl_->model, ids, seeds, gen, impl_->grammar.get());
  std::vector<SampleResult> results(prompts.size());
  for (size_t i = 0; i < prompts.size(); ++i) {
    std::vector<SampleResult> candidates;
    for (size_t row = first_row[i]; row < first_row[i + 1]; ++row)
      candidates.push_back(parse_answer(prompts[i], out[row], tokenizer, job));
    size_t chosen = 0;
    if (candidates.size() > 1) {
      std::vector<KeyCandidateScore> scores;
      for (const SampleResult& c : candidates)
        scores.push_back(score_key_candidate(c.codes, c.strict_ok, prompts[i].condition, impl_->decoder));
      chosen = best_key_candidate(scores);
    }
    SampleResult& r = results[i] = std::move(candidates[chosen]);
    r.candidate = int64_t(chosen);
    r.candidates = int64_t(candidates.size());
    if (decoding == Decoding::motions && !r.codes.empty()) {
      DecodedMotion m = impl_->decoder.decode(r.codes);
      r.features = std::move(m.features);
      r.joints = std::move(m.positions);
    }
  }
  impl_->model->train(was_training);
  return results;
}

std::vector<SampleResult> run_generate(const GenerateJob& job, const std::vector<PromptSpec>& prompts,
                                       bool write_files) {
  std::vector<SampleResult> results = MotionGenerator(job).generate(prompts);
  for (SampleResult& r : results) {
    if (!r.strict_ok) spdlog::warn("{}: answer does not parse as codes ({})", r.prompt.name, r.error);
    if (write_files) r.dir = write_sample(job, r);
  }
  return results;
}

}  // namespace mg
