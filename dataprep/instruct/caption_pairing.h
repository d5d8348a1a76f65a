#pragma once
// Which captions describe which codes. A caption belongs to a clip of motions.h5; a code
// sequence of codes.h5 encodes rows [start, start + downsample*L) of one clip. With
// spans honoured, a caption of the time span [t0, t1) s is paired with the codes of that
// span only:
//   begin = floor((t0*fps - start) / downsample), end = floor((t1*fps - start) / downsample)
// clamped to [0, L] (for start = 0 this is codes[floor(t0*fps/4) : floor(t1*fps/4)],
// docs/method.md#caption-pairing). A 0,0 span means the whole clip. A span caption with fewer
// than min_span_codes codes is not used. With spans ignored (the reference), every caption
// of the clip gets the whole sequence.
#include <cstdint>
#include <vector>

#include "dataprep/h5/codes_file.h"
#include "dataprep/instruct/instruct_options.h"
#include "dataprep/instruct/motion_captions.h"

namespace mg {

struct CaptionSlice {
  int32_t caption;      // index into motions.h5 /captions
  int32_t begin, end;   // codes [begin, end) of the sequence
};

struct CaptionPairing {
  std::vector<std::vector<CaptionSlice>> per_sequence;  // (N codes sequences)
  int64_t short_span = 0;    // span captions skipped: fewer than min_span_codes codes
  int64_t empty_text = 0;    // captions skipped: empty text
};

// Throws mg::Error (BadInput) naming codes.h5 when a sequence refers to a clip that
// motions.h5 does not have.
CaptionPairing pair_captions(const MotionCaptions& captions, const CodesFile& codes,
                             const InstructOptions& options, const std::string& codes_path);

}  // namespace mg
