#include "trainer/base_lm/base_lm.h"

#include <spdlog/spdlog.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "trainer/base_lm/pretrain.h"
#include "trainer/distributed/communicator.h"
#include "trainer/distributed/run_agreed.h"
#include "trainer/llama/llama_model.h"
#include "trainer/llama/peft_adapter.h"

namespace mg {

namespace {

LlamaConfig base_config(const BaseLmOptions& o, const Tokenizer& tok) {
  if (o.hidden_size % o.heads != 0)
    throw bad_input("hidden_size must be divisible by heads").field("base_lm.hidden_size");
  if (o.heads % o.kv_heads != 0)
    throw bad_input("heads must be divisible by kv_heads").field("base_lm.kv_heads");
  LlamaConfig c;
  c.hidden_size = o.hidden_size;
  c.intermediate_size = o.intermediate_size;
  c.num_hidden_layers = o.layers;
  c.num_attention_heads = o.heads;
  c.num_key_value_heads = o.kv_heads;
  c.head_dim = o.hidden_size / o.heads;
  c.vocab_size = tok.vocab_size();
  c.max_position_embeddings = o.max_positions;
  c.rms_norm_eps = 1e-5;
  c.bos_token_id = tok.bos_id();
  c.eos_token_id = tok.eos_id();
  return c;
}

BaseLmReport create(const std::string& dir, const BaseLmInputs& inputs, const BaseLmOptions& o, uint64_t seed,
                    Communicator& comm) {
  const Tokenizer tok(inputs.tokenizer);  // validates the file
  const LlamaConfig c = base_config(o, tok);
  BaseLmReport r;
  r.vocab_size = c.vocab_size;
  r.parameters = 2 * c.vocab_size * c.hidden_size +
                 c.num_hidden_layers * (c.hidden_size * c.head_dim * (2 * c.num_attention_heads + 2 * c.num_key_value_heads) +
                                        3 * c.hidden_size * c.intermediate_size + 2 * c.hidden_size) +
                 c.hidden_size;
  if (o.pretrain_steps == 0) {
    if (!comm.is_root()) return r;
    make_dirs(dir);
    write_random_llama(dir, c, seed, DType::F32);
  } else {
    // Every rank trains the same model; rank 0 alone measures it and writes the folder.
    const PretrainCorpus corpus(read_motions_index(inputs.motions), read_codes(inputs.codes), inputs.codes, seed,
                                o.pretrain_copy_share, inputs.runs);
    LlamaModel model(c, llama_training_init(c, seed), torch::kFloat32, "initialised base");
    const PretrainReport p = pretrain_base(model, corpus, tok, o, comm);
    r.pretrain_loss = p.last_loss;
    if (!comm.is_root()) return r;
    r.copy_accuracy = copy_accuracy(model, corpus, tok, 32);
    spdlog::info("base-lm: pretrained {} steps on {} rank{} in {:.0f} s, loss {:.3f} -> {:.3f}; copies {:.1f}% of "
                 "held-out random codes (teacher-forced)", p.steps, comm.size(), comm.size() > 1 ? "s" : "", p.seconds,
                 p.first_loss, p.last_loss, 100 * r.copy_accuracy);
    make_dirs(dir);
    save_merged(dir, model, MergedLayout{});
  }
  write_file_atomically(dir + "/tokenizer.model", read_file(inputs.tokenizer));
  return r;
}

}  // namespace

BaseLmReport create_base_lm(const std::string& dir, const BaseLmInputs& inputs, const BaseLmOptions& o,
                            uint64_t seed, Communicator& comm) {
  try {
    return create(dir, inputs, o, seed, comm);
  } catch (const std::exception& e) {
    end_job_on_error(comm, e);  // an error may be one rank's alone
    throw;
  }
}

}  // namespace mg
