#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "pipeline/stages/stage_list.h"
#include "trainer/llama/lm_check.h"

namespace mg {
namespace {

// "1,2,3" -> {1,2,3}; anything else is an error naming --ids.
std::vector<int64_t> parse_ids(const std::string& text) {
  std::vector<int64_t> ids;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t pos = 0;
    long long v = -1;
    try {
      v = std::stoll(item, &pos);
    } catch (...) {
      pos = 0;
    }
    if (pos == 0 || pos != item.size()) throw bad_input("expected comma-separated integers, got '" + item + "'").field("--ids");
    ids.push_back(v);
  }
  if (ids.empty() && !text.empty()) throw bad_input("no token ids").field("--ids");
  return ids;
}

// The tokenizer for --text (required) or for decoding the continuation (if present).
std::unique_ptr<Tokenizer> open_tokenizer(const std::string& model_dir, const std::string& flag, bool required) {
  const std::string path = flag.empty() ? model_dir + "/tokenizer.model" : flag;
  if (!std::filesystem::exists(path)) {
    if (required) throw bad_input("--text needs a tokenizer, none found").file(path).hint("pass --ids or --tokenizer");
    return nullptr;
  }
  return std::make_unique<Tokenizer>(path);
}

}  // namespace

Stage make_lm_command() {
  Stage s;
  s.name = "lm";
  s.summary = "check a converted LLaMA: logits of a prompt to .npy + greedy continuation";
  s.usage =
      "motiongpt lm --model DIR [--adapter DIR] (--ids 1,2,3 | --text \"...\") --out logits.npy [--greedy N]\n"
      "DIR is a Hugging Face folder (config.json + model.safetensors or shards). --text is\n"
      "encoded with DIR/tokenizer.model (or --tokenizer) as [BOS] + tokens. The .npy holds\n"
      "float32 logits (T, V) of every prompt position; the continuation is greedy (KV cache).";
  s.needs_config = false;
  s.flags = {{"model", "Hugging Face model folder", true, ""},
             {"adapter", "PEFT adapter folder (adapter_config.json + adapter_model.safetensors)", true, ""},
             {"ids", "prompt token ids, comma separated", true, ""},
             {"text", "prompt text (needs a tokenizer)", true, ""},
             {"tokenizer", "SentencePiece model (default MODEL/tokenizer.model)", true, ""},
             {"out", "output .npy for the logits", true, "logits.npy"},
             {"greedy", "number of greedy tokens to generate", true, "0"},
             {"device", "cpu or cuda", true, "cpu"},
             {"dtype", "compute dtype: auto, float32, bfloat16", true, "auto"},
             {"weights", "frozen weights: auto, float32, bfloat16, int8", true, "auto"}};
  s.run = [](const Config&, const StageArgs& a) {
    if (a.get("model").empty()) throw bad_input("--model DIR is required").field("lm");
    LmCheckRequest rq;
    rq.model.dir = a.get("model");
    rq.model.tokenizer = a.get("tokenizer");
    rq.model.compute_dtype = a.get("dtype");
    rq.model.weights_dtype = a.get("weights");
    rq.adapter_dir = a.get("adapter");
    const std::string text = a.get("text");
    if (a.get("ids").empty() == text.empty()) throw bad_input("give exactly one of --ids and --text").field("lm");
    auto tok = open_tokenizer(rq.model.dir, rq.model.tokenizer, !text.empty());
    if (!text.empty()) {
      rq.ids.push_back(tok->bos_id());
      for (int id : tok->encode(text)) rq.ids.push_back(id);
    } else {
      rq.ids = parse_ids(a.get("ids"));
    }
    rq.out_npy = a.get("out");
    rq.greedy_tokens = a.get_int("greedy");
    if (rq.greedy_tokens < 0) throw bad_input("must be >= 0").field("--greedy");
    rq.device = a.get("device");
    LmCheckResult r = run_lm_check(rq);
    std::cout << "prompt: " << r.prompt_ids.size() << " tokens; logits (" << r.prompt_ids.size() << ", "
              << r.vocab_size << ") -> " << rq.out_npy << "\n";
    if (rq.greedy_tokens > 0) {
      std::cout << "greedy ids:";
      for (int64_t id : r.continuation) std::cout << " " << id;
      std::cout << "\n";
      if (tok) std::cout << "greedy text: " << tok->decode(std::vector<int>(r.continuation.begin(), r.continuation.end())) << "\n";
    }
    return 0;
  };
  return s;
}

}  // namespace mg
