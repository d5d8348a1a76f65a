#pragma once
// Reading motion codes out of a model's answer, in time order whatever its layout
// (dataprep/instruct/answer_layout.h). Strict: the whole answer must be "c1,c2,...,cn"
// with 0 <= ci < codebook_size (what constrained decoding guarantees); keys_first:
// "k1,...,kK;s0;...;sK", the keys a non-empty list, each run empty or a list;
// keys_then_motion: the same fields, each run after the first opening with its key.
// Lenient (the reference evaluation's rule): every maximal digit run, up to the first
// value >= codebook_size; the key-list layouts read the ';'-fields so, keys_first placing
// a key only where a ';' marks its place, keys_then_motion joining the runs as written. Unconstrained sampling reports strict failures and falls
// back to the lenient codes.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/instruct/answer_layout.h"

namespace mg {

struct ParsedAnswer {
  std::vector<int64_t> codes;
  bool strict_ok = false;
  std::string error;  // why the strict parse failed ("" when it succeeded)
};

// At most `max_codes` codes are kept (only a lenient parse can find more): the first the
// answer wrote, so a reversed answer keeps its last codes in time order.
ParsedAnswer parse_code_answer(const std::string& answer, int64_t codebook_size,
                               AnswerLayout layout = AnswerLayout::Time, int64_t max_codes = INT64_MAX);
// Codes from the decimal list "12,5,301" given on a command line or in a prompt file;
// throws mg::Error (BadInput) naming `what` for a malformed list or a code out of range.
std::vector<int64_t> parse_code_list(const std::string& text, int64_t codebook_size,
                                     const std::string& what);

}  // namespace mg
