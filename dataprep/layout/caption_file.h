#pragma once
// HumanML3D / KIT-ML caption files `texts/<id>.txt` (docs/motion-representation.md#dataset-layout): one
// caption per line, `caption#tokens#start#end`, split on '#' after stripping the line;
// exactly 4 fields. start/end are seconds (Python str(float)); `0.0#0.0` means the whole
// clip; a `nan` start or end counts as 0.0. Blank lines are skipped.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/prepare/raw_clip.h"

namespace mg {

// One line. `file` and `row` (1-based line number) only name the place in errors.
// Throws mg::Error (BadInput) naming file, field (caption/start/end) and row for a line
// that is not valid UTF-8, without exactly 4 fields, with an empty caption, or with a
// start/end that is not a number >= 0.
Caption parse_caption_line(const std::string& line, const std::string& file, int64_t row);

// Every caption of a file, in file order (possibly none).
std::vector<Caption> read_caption_file(const std::string& path);

// The feature rows a caption covers at `fps`: [floor(fps*start), floor(fps*end)) clamped
// to [0, rows] (the reference loaders' slicing), or [0, rows) for a whole-clip caption.
struct RowSpan {
  int64_t begin = 0, end = 0;
  int64_t length() const { return end > begin ? end - begin : 0; }
};
RowSpan caption_rows(const Caption& c, double fps, int64_t rows);
bool is_whole_clip(const Caption& c);  // start == end == 0

}  // namespace mg
