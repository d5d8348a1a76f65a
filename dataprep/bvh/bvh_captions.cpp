// The BVH caption side file: "<file stem>#<caption>[#<tokens>#<start>#<end>]" lines.
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/strings.h"
#include "core/utf8.h"
#include "dataprep/bvh/bvh_reader.h"

namespace mg {
namespace {

std::vector<std::string> split_hash(const std::string& s) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t p; (p = s.find('#', start)) != std::string::npos; start = p + 1)
    parts.push_back(s.substr(start, p - start));
  parts.push_back(s.substr(start));
  return parts;
}

double parse_seconds(const std::string& w, const std::string& path, int line, const char* what) {
  double v = 0;
  const std::string t = trim(w);
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v) ||
      v < 0)
    throw bad_input(std::string(what) + " '" + w + "' is not a time in seconds")
        .file(path).field("line " + std::to_string(line));
  return v;
}

}  // namespace

std::map<std::string, std::vector<Caption>> read_bvh_captions(const std::string& path) {
  std::istringstream in(read_file(path));
  std::map<std::string, std::vector<Caption>> out;
  std::string raw;
  for (int line = 1; std::getline(in, raw); ++line) {
    const std::string s = trim(raw);
    if (s.empty() || s.rfind("//", 0) == 0) continue;
    require_utf8_line(raw, path, line);  // motions.h5 stores captions as UTF-8
    const std::vector<std::string> f = split_hash(s);
    auto fail = [&](const std::string& msg) {
      return bad_input(msg).file(path).field("line " + std::to_string(line))
          .hint("lines are '<file stem>#<caption>' or '<stem>#<caption>#<tokens>#<start>#<end>'");
    };
    if (f.size() != 2 && f.size() != 5)
      throw fail("expected 2 or 5 '#'-separated fields, found " + std::to_string(f.size()));
    Caption c;
    const std::string stem = trim(f[0]);
    c.text = trim(f[1]);
    if (stem.empty()) throw fail("empty file stem");
    if (c.text.empty()) throw fail("empty caption");
    if (f.size() == 5) {
      c.tokens = trim(f[2]);
      c.start = parse_seconds(f[3], path, line, "start");
      c.end = parse_seconds(f[4], path, line, "end");
      if (c.end < c.start && c.end != 0) throw fail("end is before start");
    }
    out[stem].push_back(std::move(c));
  }
  return out;
}

}  // namespace mg
