#include "dataprep/layout/kit_annotations.h"

#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"

namespace mg {

namespace {

// A span within 1 ms of [0, duration] is the whole clip (durations are written with
// 2-3 decimals, like the ends).
constexpr double kWholeClipSlack = 1e-3;

Caption parse_annotation(const Json& a, const std::string& file, const std::string& where,
                         double duration) {
  Caption c;
  c.text = a.at("text").as_string(where + ".text");
  if (c.text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw bad_input("empty caption text").file(file).field(where + ".text");
  double start = a.at("start").as_double(where + ".start");
  double end = a.at("end").as_double(where + ".end");
  if (!std::isfinite(start) || !std::isfinite(end) || start < 0 || end < start)
    throw bad_input("span [" + std::to_string(start) + ", " + std::to_string(end) +
                    "] must satisfy 0 <= start <= end")
        .file(file).field(where);
  bool whole = start <= kWholeClipSlack && std::fabs(end - duration) <= kWholeClipSlack;
  c.start = whole ? 0.0 : start;
  c.end = whole ? 0.0 : end;
  return c;
}

}  // namespace

std::map<std::string, KitAnnotation> read_kit_annotations(const std::string& path) {
  Json root = Json::parse(read_file(path), path);
  std::map<std::string, KitAnnotation> out;
  try {
    for (const auto& [id, entry] : root.as_object(path)) {
      const std::string where = id;
      KitAnnotation k;
      k.path = entry.at("path").as_string(where + ".path");
      k.duration = entry.at("duration").as_double(where + ".duration");
      if (!(k.duration > 0)) throw bad_input("duration must be positive").file(path).field(where + ".duration");
      const Json::Array& anns = entry.at("annotations").as_array(where + ".annotations");
      for (size_t i = 0; i < anns.size(); ++i)
        k.captions.push_back(parse_annotation(anns[i], path, where + ".annotations[" +
                                                  std::to_string(i) + "]", k.duration));
      out.emplace(id, std::move(k));
    }
  } catch (Error& e) {
    if (e.file_path().empty()) e.file(path);  // Json accessors name the field, not the file
    throw;
  }
  return out;
}

}  // namespace mg
