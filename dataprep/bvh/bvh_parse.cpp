// BVH parser: hierarchy by tokens (layout-free), motion table by lines (one frame a line).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/bvh/bvh_file.h"

namespace mg {
namespace {

struct Token {
  std::string_view text;
  int line = 0;  // 1-based
};

// The text split into lines (CR, LF or CRLF end a line); views into `text`.
std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\n' && text[i] != '\r') continue;
    lines.push_back(text.substr(start, i - start));
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    start = i + 1;
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

// Whitespace-separated words of one line.
template <typename Fn>
void for_each_word(std::string_view line, Fn&& fn) {
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    if (j > i) fn(line.substr(i, j - i));
    i = j;
  }
}

// Parses a whole word as a double ("+1", ".5", "-0.0", "1e-3"); false if not numeric.
bool parse_number(std::string_view w, double* out) {
  if (!w.empty() && w[0] == '+') w.remove_prefix(1);
  if (w.empty()) return false;
  auto r = std::from_chars(w.data(), w.data() + w.size(), *out);
  return r.ec == std::errc() && r.ptr == w.data() + w.size() && std::isfinite(*out);
}

class HierarchyParser {
 public:
  HierarchyParser(std::vector<Token> tokens, BvhMotion* m) : t_(std::move(tokens)), m_(m) {}

  // Parses HIERARCHY ROOT ... up to the root's closing brace.
  void parse() {
    expect("HIERARCHY");
    if (!at("ROOT")) fail(peek_line(), "expected ROOT after HIERARCHY");
    ++pos_;
    parse_joint(-1);
    if (pos_ < t_.size())
      fail(t_[pos_].line, "unexpected '" + std::string(t_[pos_].text) +
                              "' after the root joint (one ROOT per file; unbalanced braces?)");
  }

 private:
  [[noreturn]] void fail(int line, const std::string& msg) const {
    throw bad_input(msg).file(m_->path).field("line " + std::to_string(line));
  }
  int peek_line() const { return pos_ < t_.size() ? t_[pos_].line : last_line(); }
  int last_line() const { return t_.empty() ? 1 : t_.back().line; }
  bool at(std::string_view w) const { return pos_ < t_.size() && t_[pos_].text == w; }
  void expect(std::string_view w) {
    if (!at(w)) {
      const std::string got = pos_ < t_.size() ? "'" + std::string(t_[pos_].text) + "'"
                                               : "the end of the hierarchy";
      fail(peek_line(), "expected '" + std::string(w) + "', found " + got +
                            (w == "}" || w == "{" ? " (unbalanced braces?)" : ""));
    }
    ++pos_;
  }
  // The joint name: the words after ROOT/JOINT on the same line, '{' excluded.
  std::string take_name(int line) {
    std::string name;
    while (pos_ < t_.size() && t_[pos_].line == line && t_[pos_].text != "{") {
      if (!name.empty()) name += ' ';
      name += t_[pos_++].text;
    }
    if (name.empty()) fail(line, "joint without a name");
    return name;
  }
  std::array<double, 3> parse_offset() {
    const int line = peek_line();
    expect("OFFSET");
    std::array<double, 3> v{};
    for (int k = 0; k < 3; ++k) {
      if (pos_ >= t_.size() || !parse_number(t_[pos_].text, &v[k]))
        fail(line, "OFFSET needs 3 numbers");
      ++pos_;
    }
    return v;
  }
  std::vector<BvhChannel> parse_channels(bool root);
  void parse_joint(int parent);
  void parse_end_site(int parent);

  std::vector<Token> t_;
  size_t pos_ = 0;
  BvhMotion* m_;
};

std::vector<BvhChannel> HierarchyParser::parse_channels(bool root) {
  const int line = peek_line();
  expect("CHANNELS");
  double n = 0;
  if (pos_ >= t_.size() || !parse_number(t_[pos_].text, &n) || n != std::floor(n) || n < 0)
    fail(line, "CHANNELS needs a channel count");
  ++pos_;
  if (n != 3 && n != 6 && !(n == 0 && !root))
    fail(line, "bad channel count " + std::to_string(static_cast<int>(n)) +
                   " (expected 3 or 6)");
  static const std::pair<std::string_view, BvhChannel> kNames[] = {
      {"Xposition", BvhChannel::Xposition}, {"Yposition", BvhChannel::Yposition},
      {"Zposition", BvhChannel::Zposition}, {"Xrotation", BvhChannel::Xrotation},
      {"Yrotation", BvhChannel::Yrotation}, {"Zrotation", BvhChannel::Zrotation}};
  std::vector<BvhChannel> out;
  for (int k = 0; k < static_cast<int>(n); ++k) {
    if (pos_ >= t_.size() || t_[pos_].line != line)
      fail(line, "CHANNELS lists fewer names than its count " + std::to_string(int(n)));
    bool found = false;
    for (const auto& [name, ch] : kNames)
      if (t_[pos_].text == name) out.push_back(ch), found = true;
    if (!found) fail(line, "unknown channel name '" + std::string(t_[pos_].text) + "'");
    ++pos_;
  }
  if (pos_ < t_.size() && t_[pos_].line == line)
    fail(line, "CHANNELS lists more names than its count " + std::to_string(int(n)));
  return out;
}

void HierarchyParser::parse_joint(int parent) {
  const int line = t_[pos_ - 1].line;
  BvhJoint j;
  j.name = take_name(line);
  j.parent = parent;
  j.line = line;
  expect("{");
  j.offset = parse_offset();
  j.channels = parse_channels(parent < 0);
  j.first_channel = m_->channels;
  m_->channels += static_cast<int>(j.channels.size());
  const int self = static_cast<int>(m_->joints.size());
  m_->joints.push_back(std::move(j));
  while (!at("}")) {
    if (at("JOINT")) {
      ++pos_;
      parse_joint(self);
    } else if (at("End")) {
      ++pos_;
      parse_end_site(self);
    } else if (pos_ >= t_.size()) {
      fail(last_line(), "joint '" + m_->joints[self].name + "' (line " +
                            std::to_string(line) + ") is not closed (unbalanced braces)");
    } else {
      fail(t_[pos_].line, "expected JOINT, End Site or '}', found '" +
                              std::string(t_[pos_].text) + "'");
    }
  }
  ++pos_;
}

void HierarchyParser::parse_end_site(int parent) {
  expect("Site");
  expect("{");
  m_->end_sites.push_back({parent, parse_offset()});
  expect("}");
}

// Position of the first line whose first word is `word`, or lines.size().
size_t find_line(const std::vector<std::string_view>& lines, size_t from, std::string_view word) {
  for (size_t i = from; i < lines.size(); ++i) {
    std::string_view first;
    for_each_word(lines[i], [&](std::string_view w) { if (first.empty()) first = w; });
    if (first == word) return i;
  }
  return lines.size();
}

// "Frames: N" / "Frame Time: x": the number after the label (label may hug it).
double header_value(const BvhMotion& m, std::string_view line, int lineno,
                    std::string_view label) {
  std::string s(line);
  const size_t p = s.find(label);
  if (p == std::string::npos)
    throw bad_input("expected '" + std::string(label) + "'")
        .file(m.path).field("line " + std::to_string(lineno));
  std::vector<std::string_view> words;
  std::string_view rest = std::string_view(line).substr(p + label.size());
  for_each_word(rest, [&](std::string_view w) { words.push_back(w); });
  double v = 0;
  if (words.size() != 1 || !parse_number(words[0], &v))
    throw bad_input("'" + std::string(label) + "' needs one number")
        .file(m.path).field("line " + std::to_string(lineno));
  return v;
}

void parse_motion(const std::vector<std::string_view>& lines, size_t motion_line, BvhMotion* m) {
  size_t i = motion_line + 1;
  while (i < lines.size() && lines[i].find_first_not_of(" \t") == std::string_view::npos) ++i;
  const int frames_line = static_cast<int>(i) + 1;
  const double frames = header_value(*m, i < lines.size() ? lines[i] : "", frames_line, "Frames:");
  if (frames < 0 || frames != std::floor(frames))
    throw bad_input("Frames must be a non-negative integer")
        .file(m->path).field("line " + std::to_string(frames_line));
  ++i;
  m->frame_time = header_value(*m, i < lines.size() ? lines[i] : "", int(i) + 1, "Frame Time:");
  if (!(m->frame_time > 0))
    throw bad_input("Frame Time must be positive").file(m->path).field("line " + std::to_string(i + 1));
  m->frames = static_cast<int64_t>(frames);
  // Reserve no more than the remaining lines can hold: a huge Frames count must end in
  // the mismatch error below, not in an allocation failure.
  const size_t room = std::min<size_t>(static_cast<size_t>(m->frames), lines.size() - i);
  m->values.reserve(room * m->channels);
  int64_t seen = 0;
  for (++i; i < lines.size(); ++i) {
    int count = 0;
    for_each_word(lines[i], [&](std::string_view w) {
      double v = 0;
      if (!parse_number(w, &v))
        throw bad_input("non-numeric value '" + std::string(w) + "' in frame " +
                        std::to_string(seen)).file(m->path).field("line " + std::to_string(i + 1));
      if (count++ < m->channels) m->values.push_back(v);
    });
    if (count == 0) continue;  // blank line (trailing newlines)
    if (count != m->channels)
      throw bad_input("frame " + std::to_string(seen) + " has " + std::to_string(count) +
                      " values, expected " + std::to_string(m->channels) + " channels")
          .file(m->path).field("line " + std::to_string(i + 1));
    ++seen;
  }
  if (seen != m->frames)
    throw bad_input("Frames: " + std::to_string(m->frames) + " but the file has " +
                    std::to_string(seen) + " frame lines")
        .file(m->path).field("line " + std::to_string(frames_line));
}

}  // namespace

int BvhMotion::find(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

BvhMotion parse_bvh(const std::string& text, const std::string& path) {
  BvhMotion m;
  m.path = path;
  const std::vector<std::string_view> lines = split_lines(text);
  const size_t hierarchy = find_line(lines, 0, "HIERARCHY");
  if (hierarchy == lines.size())
    throw bad_input("not a BVH file: no HIERARCHY section").file(path).field("line 1");
  const size_t motion = find_line(lines, hierarchy + 1, "MOTION");
  if (motion == lines.size())
    throw bad_input("no MOTION section").file(path)
        .field("line " + std::to_string(lines.size()));
  std::vector<Token> tokens;
  for (size_t i = hierarchy; i < motion; ++i)
    for_each_word(lines[i], [&](std::string_view w) {
      // Braces may hug a word ("{OFFSET"); split them off.
      while (!w.empty()) {
        const size_t b = w.find_first_of("{}");
        if (b == std::string_view::npos) { tokens.push_back({w, int(i) + 1}); break; }
        if (b > 0) tokens.push_back({w.substr(0, b), int(i) + 1});
        tokens.push_back({w.substr(b, 1), int(i) + 1});
        w.remove_prefix(b + 1);
      }
    });
  HierarchyParser(std::move(tokens), &m).parse();
  parse_motion(lines, motion, &m);
  return m;
}

BvhMotion read_bvh(const std::string& path) { return parse_bvh(read_file(path), path); }

}  // namespace mg
