#pragma once
// The demo base's pretraining text, from the train split only: documents of four kinds,
// each a pure function of (seed, document index):
//   captions  3 to 6 captions of random train motions, one after the other
//   codes     the code list of a random train sequence, "12,40,301,..."
//   repeat    a code list, a line break, and the same list again (text that repeats
//             itself, which is where language models learn to copy from the context)
//   runs      (with `runs`) a code list cut into 2 to 6 runs by ';' at random points,
//             runs possibly empty: key-list answers separate their runs so, and a
//             piece the base never saw keeps a head row LoRA hardly raises
//   copy      3 to 12 uniformly random codes, a line break, the same codes again: only
//             copying by content predicts the second half, which is what a key
//             condition asks (docs/method.md#the-demos-base-model); a `copy_share` of
//             the documents, the other kinds sharing the rest equally
// Never a caption beside its codes, never the instruction template: what links text to
// motion is left for LoRA fine-tuning to learn.
#include <cstdint>
#include <string>
#include <vector>

#include "core/random.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/tokenizer/tokenizer.h"

namespace mg {

class PretrainCorpus {
 public:
  // mg::Error (BadInput) naming the file when the train split has no caption or code list.
  PretrainCorpus(const MotionsFile& motions, const CodesFile& codes, const std::string& source, uint64_t seed,
                 double copy_share = 0, bool runs = false);
  // Document `index` as text.
  std::string document(int64_t index) const;
  // Uniformly random codes, a line break, and the same codes again, from a stream of its
  // own (never a training document): a probe of how well a base copies by content.
  std::string held_out_copy(int64_t index) const;
  // [BOS] + tokens + [EOS], cut to max_len tokens.
  std::vector<int32_t> tokens(const Tokenizer& tokenizer, int64_t index, int max_len) const;

 private:
  std::string random_copy(SplitMix64& rng, int64_t min_codes, int64_t max_codes) const;
  std::vector<std::string> captions_;
  std::vector<std::vector<int64_t>> code_seqs_;  // the train sequences' codes
  int64_t codebook_size_;
  uint64_t seed_;
  double copy_share_;
  bool runs_;
};

}  // namespace mg
