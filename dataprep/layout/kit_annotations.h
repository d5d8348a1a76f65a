#pragma once
// The TMR KIT-ML annotation file (fixtures/kit/tmr_kitml_annotations.json, MIT): a JSON
// object id -> {"path": AMASS path, "duration": seconds, "annotations": [{"seg_id",
// "text", "start", "end"}]}. Its spans cover the whole clip (start 0, end = duration,
// check C-24, docs/motion-representation.md#checks); such a span is stored as the dataset's
// whole-clip marker 0.0#0.0, any other span is kept in seconds.
#include <map>
#include <string>
#include <vector>

#include "dataprep/prepare/raw_clip.h"

namespace mg {

struct KitAnnotation {
  std::string path;               // AMASS source path
  double duration = 0;            // seconds
  std::vector<Caption> captions;  // tokens are empty (TMR ships none)
};

// Throws mg::Error (BadInput) naming the file and the id/field for malformed JSON, a
// missing field, an empty text, a negative or reversed span.
std::map<std::string, KitAnnotation> read_kit_annotations(const std::string& path);

}  // namespace mg
