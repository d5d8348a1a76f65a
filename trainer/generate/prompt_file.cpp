#include <fstream>
#include <set>

#include "core/error.h"
#include "core/json.h"
#include "trainer/generate/answer_parser.h"
#include "trainer/generate/generate.h"

namespace mg {

std::vector<PromptSpec> read_prompt_file(const std::string& path, int64_t codebook_size) {
  std::ifstream in(path);
  if (!in) throw bad_input("cannot open prompt file").file(path);
  std::vector<PromptSpec> out;
  std::set<std::string> names;
  std::string line;
  for (int64_t n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = "line " + std::to_string(n);
    try {
      Json j = Json::parse(line, path);
      PromptSpec p;
      p.task = j.contains("task") ? parse_task(j.at("task").as_string("task")) : TaskKind::T2M;
      // The tasks without a caption (m2t, *_notext) take none; the others need one.
      if (j.contains("text") || task_has_caption(p.task)) p.text = j.at("text").as_string("text");
      if (j.contains("codes")) {
        const Json& c = j.at("codes");
        if (c.is_string()) {
          p.condition = parse_code_list(c.as_string(), codebook_size, "codes");
        } else {
          for (const Json& v : c.as_array("codes")) {
            int64_t code = v.as_int("codes[]");
            if (code < 0 || code >= codebook_size)
              throw bad_input("code " + std::to_string(code) + " is outside the codebook (size " +
                              std::to_string(codebook_size) + ")").field("codes");
            p.condition.push_back(code);
          }
        }
      }
      p.name = j.contains("name") ? j.at("name").as_string("name")
                                  : "prompt" + std::to_string(out.size() + 1);
      if (!names.insert(p.name).second) throw bad_input("duplicate name '" + p.name + "'").field("name");
      p.seed_key = uint64_t(out.size());
      out.push_back(std::move(p));
    } catch (Error& e) {
      // "prompts.jsonl: line 3: codes: ..." (1-based, as editors count; Error::row would
      // print "row").
      if (e.file_path().empty()) e.file(path);
      e.field(e.field_name().empty() ? where : where + ": " + e.field_name());
      throw;
    }
  }
  if (out.empty()) throw bad_input("prompt file has no prompts").file(path);
  return out;
}

}  // namespace mg
