#include "trainer/evaluate/sharded_answers.h"

#include <utility>

#include "core/error.h"
#include "trainer/distributed/communicator.h"
#include "trainer/distributed/run_agreed.h"

namespace mg {
namespace {

// An answer as int64 words: parsed, code count, codes, text bytes, the text one byte a
// word (captions are short).
void pack(const Answer& a, std::vector<int64_t>& out) {
  out.push_back(a.parsed ? 1 : 0);
  out.push_back(int64_t(a.codes.size()));
  out.insert(out.end(), a.codes.begin(), a.codes.end());
  out.push_back(int64_t(a.text.size()));
  for (unsigned char c : a.text) out.push_back(int64_t(c));
}

}  // namespace

std::vector<Answer> ShardedAnswers::answer(const std::vector<EvalPrompt>& prompts) {
  const int world = comm_.size(), rank = comm_.rank();
  if (world == 1) return inner_.answer(prompts);
  std::vector<EvalPrompt> mine;
  for (size_t i = size_t(rank); i < prompts.size(); i += size_t(world)) mine.push_back(prompts[i]);
  std::vector<Answer> answered;
  run_agreed(comm_, [&] { answered = inner_.answer(mine); });
  if (answered.size() != mine.size()) throw internal_error("ShardedAnswers: the answer source lost prompts");
  std::vector<int64_t> packed;
  for (const Answer& a : answered) pack(a, packed);

  // All-gather as one broadcast per rank: the collectives of Communicator are enough,
  // and a chunk of answers is a few kilobytes.
  std::vector<Answer> out(prompts.size());
  for (int root = 0; root < world; ++root) {
    std::vector<int64_t> buffer = root == rank ? std::move(packed) : std::vector<int64_t>();
    int64_t words = int64_t(buffer.size());
    broadcast_int64(comm_, words, root);
    buffer.resize(size_t(words));
    if (words > 0) comm_.broadcast(buffer.data(), size_t(words) * sizeof(int64_t), root);
    size_t at = 0;
    for (size_t i = size_t(root); i < prompts.size(); i += size_t(world)) {
      if (at + 2 > buffer.size()) throw internal_error("ShardedAnswers: rank " + std::to_string(root) + " sent too few answers");
      Answer& a = out[i];
      a.parsed = buffer[at] != 0;
      const size_t count = size_t(buffer[at + 1]);
      at += 2;
      if (at + count > buffer.size()) throw internal_error("ShardedAnswers: a truncated answer from rank " + std::to_string(root));
      a.codes.assign(buffer.begin() + long(at), buffer.begin() + long(at + count));
      at += count;
      if (at + 1 > buffer.size()) throw internal_error("ShardedAnswers: a truncated answer from rank " + std::to_string(root));
      const size_t bytes = size_t(buffer[at++]);
      if (at + bytes > buffer.size()) throw internal_error("ShardedAnswers: a truncated text from rank " + std::to_string(root));
      for (size_t k = 0; k < bytes; ++k) a.text += char(buffer[at + k]);
      at += bytes;
    }
    if (at != buffer.size()) throw internal_error("ShardedAnswers: rank " + std::to_string(root) + " sent extra answers");
  }
  return out;
}

}  // namespace mg
