#pragma once
// Captions of a mirror copy (`M` ids): left and right swap, and so do the turning
// senses. HumanML3D's own replacement list is not public (docs/motion-representation.md#mirroring),
// so this is our rule, applied word by word (case kept, punctuation untouched):
//   left <-> right, leftward(s) <-> rightward(s), clockwise <-> counterclockwise
//   (counter-clockwise and anticlockwise/anti-clockwise become clockwise).
// In the tokens field ("word/POS ...") the word before '/' is swapped the same way.
#include <string>
#include <vector>

#include "dataprep/prepare/raw_clip.h"

namespace mg {

std::string mirror_caption_text(const std::string& text);
Caption mirror_caption(const Caption& c);
std::vector<Caption> mirror_captions(const std::vector<Caption>& captions);

}  // namespace mg
