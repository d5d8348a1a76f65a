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
    case AnswerLayout::KeysThenMotion: return "keys_then_motion";
    case AnswerLayout::Caption: return "caption";
  }
  return "time";
}

AnswerLayouts::AnswerLayouts(const InstructOptions& o)
    : reversed_(parse_reversed_tasks(o.reversed_tasks)) {
  if (o.key_answer == "keys_first") key_ = AnswerLayout::KeysFirst;
  else if (o.key_answer == "keys_then_motion") key_ = AnswerLayout::KeysThenMotion;
  else if (o.key_answer != "in_place")
    throw bad_input("unknown key answer layout '" + o.key_answer + "'").field("instruct.key_answer")
        .hint("in_place | keys_first | keys_then_motion");
  if (any_key_list() && std::find(reversed_.begin(), reversed_.end(), TaskKind::Key) != reversed_.end())
    throw bad_input("the key task can not be both reversed and " + o.key_answer).field("instruct.reversed_tasks")
        .hint("drop key from instruct.reversed_tasks or set instruct.key_answer: in_place");
  if (std::find(reversed_.begin(), reversed_.end(), TaskKind::M2T) != reversed_.end())
    throw bad_input("m2t answers with a caption, which has no code order to reverse").field("instruct.reversed_tasks");
}

AnswerLayout AnswerLayouts::of(TaskKind task) const {
  if (task_answers_text(task)) return AnswerLayout::Caption;
  if (task == TaskKind::Key && any_key_list()) return key_;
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
    case AnswerLayout::KeysFirst:
    case AnswerLayout::KeysThenMotion: {
      if (keys.empty()) throw internal_error("format_answer: a key list without keys");
      std::vector<int16_t> listed;
      for (size_t i = 0; i < keys.size(); ++i) {
        if (keys[i] >= count || (i && keys[i] <= keys[i - 1]))
          throw internal_error("format_answer: key positions not sorted inside the sequence");
        listed.push_back(codes[keys[i]]);
      }
      std::string s = format_codes(listed);
      if (layout == AnswerLayout::KeysThenMotion) {
        size_t begin = 0;
        for (size_t key : keys) {
          s += ';' + format_codes(codes + begin, key - begin);
          begin = key;
        }
        return s + ';' + format_codes(codes + begin, count - begin);
      }
      size_t begin = 0;
      for (size_t i = 0; i <= keys.size(); ++i) {
        const size_t end = i < keys.size() ? keys[i] : count;
        s += ';' + format_codes(codes + begin, end - begin);
        begin = end + 1;
      }
      return s;
    }
    case AnswerLayout::Caption:
      break;
  }
  throw internal_error(std::string("format_answer: no code answer in layout ") + layout_name(layout));
}

}  // namespace mg
