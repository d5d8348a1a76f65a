// Caption side files: "<clip id>#<caption>[#<tokens>#<start>#<end>]" lines (caption_side_file.h).
// The 5-field form is the id and a HumanML3D texts line, parsed as caption_file.h does.
#include "dataprep/layout/caption_side_file.h"

#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/strings.h"
#include "core/utf8.h"
#include "dataprep/layout/caption_file.h"

namespace mg {

std::map<std::string, std::vector<Caption>> read_caption_side_file(const std::string& path) {
  std::istringstream in(read_file(path));
  std::map<std::string, std::vector<Caption>> out;
  std::string raw;
  for (int line = 1; std::getline(in, raw); ++line) {
    const std::string s = trim(raw);
    if (s.empty() || s.rfind("//", 0) == 0) continue;
    require_utf8_line(raw, path, line);  // motions.h5 stores captions as UTF-8
    const std::vector<std::string> f = split(s, '#');
    auto fail = [&](const std::string& msg) {
      return bad_input(msg).file(path).field("line " + std::to_string(line))
          .hint("lines are '<clip id>#<caption>' or '<id>#<caption>#<tokens>#<start>#<end>'");
    };
    if (f.size() != 2 && f.size() != 5)
      throw fail("expected 2 or 5 '#'-separated fields, found " + std::to_string(f.size()));
    const std::string id = trim(f[0]);
    if (id.empty()) throw fail("empty clip id");
    Caption c;
    if (f.size() == 5) {
      c = parse_caption_line(s.substr(s.find('#') + 1), path, line);
      if (c.end < c.start && c.end != 0) throw fail("end is before start");
    } else {
      c.text = trim(f[1]);
      if (c.text.empty()) throw fail("empty caption");
    }
    out[id].push_back(std::move(c));
  }
  return out;
}

}  // namespace mg
