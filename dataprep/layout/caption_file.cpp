#include "dataprep/layout/caption_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/strings.h"
#include "core/utf8.h"

namespace mg {

namespace {

// Python float(str) for the values the dataset writes: "0.0", "3.5", "nan".
double parse_seconds(const std::string& text, const std::string& file, int64_t row,
                     const char* field) {
  std::string t = trim(text);
  // A nan start/end is 0.0 (docs/motion-representation.md#dataset-layout).
  if (t == "nan" || t == "NaN") return 0.0;
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    throw bad_input("'" + t + "' is not a number of seconds").file(file).field(field).row(row);
  if (!std::isfinite(v) || v < 0)
    throw bad_input("'" + t + "' must be a finite number of seconds >= 0").file(file).field(field).row(row);
  return v;
}

}  // namespace

Caption parse_caption_line(const std::string& line, const std::string& file, int64_t row) {
  require_utf8_line(line, file, row);  // motions.h5 stores captions as UTF-8
  std::vector<std::string> f = split(trim(line), '#');
  if (f.size() != 4)
    throw bad_input("expected 4 '#'-separated fields (caption#tokens#start#end), got " +
                    std::to_string(f.size()))
        .file(file).row(row);
  Caption c;
  c.text = trim(f[0]);
  if (c.text.empty()) throw bad_input("empty caption").file(file).field("caption").row(row);
  c.tokens = trim(f[1]);
  c.start = parse_seconds(f[2], file, row, "start");
  c.end = parse_seconds(f[3], file, row, "end");
  return c;
}

std::vector<Caption> read_caption_file(const std::string& path) {
  const std::string text = read_file(path);
  std::vector<Caption> out;
  int64_t row = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++row;
    if (trim(line).empty()) continue;
    out.push_back(parse_caption_line(line, path, row));
  }
  return out;
}

bool is_whole_clip(const Caption& c) { return c.start == 0.0 && c.end == 0.0; }

RowSpan caption_rows(const Caption& c, double fps, int64_t rows) {
  if (is_whole_clip(c)) return {0, rows};
  // IEEE double product truncated toward zero, as int(start * fps) upstream.
  auto row_of = [&](double seconds) {
    return std::clamp<int64_t>(int64_t(std::trunc(seconds * fps)), 0, rows);
  };
  return {row_of(c.start), row_of(c.end)};
}

}  // namespace mg
