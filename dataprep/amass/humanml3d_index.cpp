// index.csv reading and its crop rules (humanml3d_index.h).
#include "dataprep/amass/humanml3d_index.h"

#include <algorithm>
#include <charconv>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/strings.h"

namespace mg {
namespace {

constexpr const char* kHeader = "source_path,start_frame,end_frame,new_name";

// Upstream's cuts, in its order: {path substring, frames at 20 fps}.
struct LeadIn {
  const char* dataset;
  int64_t frames;
};
constexpr LeadIn kLeadIns[] = {{"Eyes_Japan_Dataset", 60}, {"MPI_HDM05", 60}, {"TotalCapture", 20},
                               {"MPI_Limits", 20}, {"Transitions_mocap", 10}};

int64_t parse_frame(const std::string& s, const std::string& path, int64_t line, const char* field) {
  int64_t v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw bad_input(std::string(field) + " '" + s + "' is not an integer").file(path).field(field).row(line);
  return v;
}

// Python's clamping of a slice bound against a length.
int64_t slice_bound(int64_t i, int64_t n) { return i < 0 ? std::max<int64_t>(0, i + n) : std::min(i, n); }

}  // namespace

std::vector<IndexRow> read_humanml3d_index(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string raw;
  std::vector<IndexRow> rows;
  std::set<std::string> ids;
  for (int64_t line = 1; std::getline(in, raw); ++line) {
    const std::string s = trim(raw);
    if (line == 1) {
      if (s != kHeader)
        throw bad_input("header is not '" + std::string(kHeader) + "'").file(path).field("header").row(1);
      continue;
    }
    if (s.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(s);
    for (std::string part; std::getline(ss, part, ',');) f.push_back(part);
    if (f.size() != 4 || s.back() == ',')
      throw bad_input("expected 4 comma-separated fields").file(path).field("row").row(line);
    IndexRow r;
    r.source_path = f[0];
    r.start = parse_frame(f[1], path, line, "start_frame");
    r.end = parse_frame(f[2], path, line, "end_frame");
    if (f[3].size() <= 4 || f[3].compare(f[3].size() - 4, 4, ".npy") != 0)
      throw bad_input("new_name '" + f[3] + "' is not '<id>.npy'").file(path).field("new_name").row(line);
    r.id = f[3].substr(0, f[3].size() - 4);
    if (!ids.insert(r.id).second)
      throw bad_input("new_name '" + f[3] + "' appears twice").file(path).field("new_name").row(line);
    r.line = line;
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw bad_input("no rows").file(path).field("row");
  return rows;
}

bool is_humanact12_row(const IndexRow& r) { return r.source_path.find("humanact12") != std::string::npos; }

int64_t index_lead_in(const IndexRow& r) {
  if (is_humanact12_row(r)) return 0;
  int64_t n = 0;
  for (const LeadIn& l : kLeadIns)
    if (r.source_path.find(l.dataset) != std::string::npos) n += l.frames;
  return n;
}

FrameRange index_frames(const IndexRow& r, int64_t frames) {
  if (is_humanact12_row(r)) return {0, frames};
  const int64_t lead = std::min(index_lead_in(r), frames), n = frames - lead;
  const int64_t b = slice_bound(r.start, n), e = slice_bound(r.end, n);
  return {lead + b, lead + std::max(b, e)};
}

std::string index_relative_source(const IndexRow& r, const std::string& index_path) {
  std::string p = r.source_path;
  for (const char* prefix : {"./pose_data/", "pose_data/"})
    if (p.rfind(prefix, 0) == 0) {
      p = p.substr(std::string(prefix).size());
      if (p.empty() || p.find("..") != std::string::npos || p[0] == '/') break;
      return p;
    }
  throw bad_input("source_path '" + r.source_path + "' is not below ./pose_data/").file(index_path)
      .field("source_path").row(r.line);
}

}  // namespace mg
