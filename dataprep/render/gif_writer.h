#pragma once
// Animated GIF89a (looping) from palette images, LZW-compressed. Frames share the
// render palette; all frames must have the same size.
#include <string>
#include <vector>

#include "dataprep/render/image.h"

namespace mg {

// `delay_cs`: frame delay in centiseconds (20 fps -> 5). Written atomically.
void write_gif(const std::string& path, const std::vector<Image>& frames, int delay_cs);
// The encoded bytes (exposed for tests).
std::string encode_gif(const std::vector<Image>& frames, int delay_cs);

}  // namespace mg
