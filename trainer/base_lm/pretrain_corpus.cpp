#include "trainer/base_lm/pretrain_corpus.h"

#include <algorithm>

#include "core/error.h"
#include "core/random.h"

namespace mg {

namespace {
constexpr uint64_t kDocumentStream = 41;
constexpr uint64_t kHeldOutCopyStream = 42;
constexpr uint64_t kCopyStream = 43;

std::string code_list(const std::vector<int64_t>& codes) {
  std::string list;
  for (int64_t code : codes) list += (list.empty() ? "" : ",") + std::to_string(code);
  return list;
}
}

PretrainCorpus::PretrainCorpus(const MotionsFile& m, const CodesFile& c, const std::string& source, uint64_t seed,
                               double copy_share, bool runs)
    : codebook_size_(c.codebook_size), seed_(seed), copy_share_(copy_share), runs_(runs) {
  std::vector<char> train(size_t(m.clips()), 0);
  for (int32_t i : m.splits.at("train")) train[size_t(i)] = 1;
  for (size_t k = 0; k < m.caption_text.size(); ++k)
    if (train[size_t(m.caption_motion[k])]) captions_.push_back(m.caption_text[k]);
  auto it = c.splits.find("train");
  if (it != c.splits.end())
    for (int32_t s : it->second) {
      std::vector<int64_t> seq(c.codes.begin() + c.offsets[size_t(s)], c.codes.begin() + c.offsets[size_t(s) + 1]);
      if (!seq.empty()) code_seqs_.push_back(std::move(seq));
    }
  if (captions_.empty() || code_seqs_.empty())
    throw bad_input("the train split has no captions or no code lists to pretrain on").file(source)
        .field("base_lm.pretrain_steps");
}

std::string PretrainCorpus::document(int64_t index) const {
  // Copies come from a stream of their own: the documents they do not replace are the
  // ones of the corpus without copies.
  if (copy_share_ > 0) {
    SplitMix64 copy(seed_, {kCopyStream, uint64_t(index)});
    if (copy.uniform(0, 1) < copy_share_) return random_copy(copy, 3, 12);
  }
  SplitMix64 rng(seed_, {kDocumentStream, uint64_t(index)});
  switch (rng.below(runs_ ? 4 : 3)) {
    case 0: {
      std::string doc;
      for (int64_t n = rng.between(3, 6); n > 0; --n)
        doc += (doc.empty() ? "" : " ") + captions_[rng.below(captions_.size())];
      return doc;
    }
    case 1:
      return code_list(code_seqs_[rng.below(code_seqs_.size())]);
    case 2: {
      const std::string list = code_list(code_seqs_[rng.below(code_seqs_.size())]);
      return list + "\n" + list;
    }
    default: {
      // Cut points drawn with replacement, so a run may be empty (adjacent keys).
      const std::vector<int64_t>& seq = code_seqs_[rng.below(code_seqs_.size())];
      std::vector<size_t> cuts(size_t(rng.between(1, 5)));
      for (size_t& cut : cuts) cut = size_t(rng.below(seq.size() + 1));
      std::sort(cuts.begin(), cuts.end());
      std::string doc;
      size_t next = 0;
      for (size_t k = 0; k <= seq.size(); ++k) {
        for (; next < cuts.size() && cuts[next] == k; ++next) doc += ";";
        if (k < seq.size()) doc += (doc.empty() || doc.back() == ';' ? "" : ",") + std::to_string(seq[k]);
      }
      return doc;
    }
  }
}

// Uniformly random codes can only be predicted the second time by copying them, by
// content: what a key condition asks of the base, and what predictable motion lists do
// not test.
std::string PretrainCorpus::random_copy(SplitMix64& rng, int64_t min_codes, int64_t max_codes) const {
  std::string list;
  for (int64_t n = rng.between(min_codes, max_codes); n > 0; --n)
    list += (list.empty() ? "" : ",") + std::to_string(rng.below(uint64_t(codebook_size_)));
  return list + "\n" + list;
}

std::string PretrainCorpus::held_out_copy(int64_t index) const {
  SplitMix64 rng(seed_, {kHeldOutCopyStream, uint64_t(index)});
  return random_copy(rng, 3, 12);
}

std::vector<int32_t> PretrainCorpus::tokens(const Tokenizer& tokenizer, int64_t index, int max_len) const {
  std::vector<int32_t> t = {int32_t(tokenizer.bos_id())};
  for (int id : tokenizer.encode(document(index))) t.push_back(id);
  t.push_back(int32_t(tokenizer.eos_id()));
  if (int(t.size()) > max_len) t.resize(size_t(max_len));
  return t;
}

}  // namespace mg
