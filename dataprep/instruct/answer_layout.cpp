#include "dataprep/instruct/answer_layout.h"

#include <algorithm>

#include "core/error.h"
#include "dataprep/instruct/instruction_builder.h"
#include "dataprep/instruct/prompt_template.h"

namespace mg {

const char* layout_name(AnswerLayout layout) {
  switch (layout) {
    case AnswerLayout::Time: return "time";
    case AnswerLayout::Reversed: return "reversed";
    case AnswerLayout::KeysFirst: return "keys_first";
  }
  return "time";
}

AnswerLayouts::AnswerLayouts(const InstructOptions& o)
    : reversed_(parse_reversed_tasks(o.reversed_tasks)), keys_first_(o.key_answer == "keys_first") {
  if (o.key_answer != "in_place" && o.key_answer != "keys_first")
    throw bad_input("unknown key answer layout '" + o.key_answer + "'").field("instruct.key_answer")
        .hint("in_place | keys_first");
  if (keys_first_ && std::find(reversed_.begin(), reversed_.end(), TaskKind::Key) != reversed_.end())
    throw bad_input("the key task can not be both reversed and keys_first").field("instruct.reversed_tasks")
        .hint("drop key from instruct.reversed_tasks or set instruct.key_answer: in_place");
}

AnswerLayout AnswerLayouts::of(TaskKind task) const {
  if (task == TaskKind::Key && keys_first_) return AnswerLayout::KeysFirst;
  if (std::find(reversed_.begin(), reversed_.end(), task) != reversed_.end()) return AnswerLayout::Reversed;
  return AnswerLayout::Time;
}

std::string format_answer(const int16_t* codes, size_t count, AnswerLayout layout,
                          const std::vector<size_t>& keys) {
  switch (layout) {
    case AnswerLayout::Time:
      return format_codes(codes, count);
    case AnswerLayout::Reversed: {
      std::vector<int16_t> order(codes, codes + count);
      std::reverse(order.begin(), order.end());
      return format_codes(order);
    }
    case AnswerLayout::KeysFirst: {
      if (keys.empty()) throw internal_error("format_answer: keys_first without keys");
      std::vector<int16_t> listed;
      for (size_t i = 0; i < keys.size(); ++i) {
        if (keys[i] >= count || (i && keys[i] <= keys[i - 1]))
          throw internal_error("format_answer: key positions not sorted inside the sequence");
        listed.push_back(codes[keys[i]]);
      }
      std::string s = format_codes(listed);
      size_t begin = 0;
      for (size_t i = 0; i <= keys.size(); ++i) {
        const size_t end = i < keys.size() ? keys[i] : count;
        s += ';' + format_codes(codes + begin, end - begin);
        begin = end + 1;
      }
      return s;
    }
  }
  throw internal_error("format_answer: unknown layout");
}

}  // namespace mg
