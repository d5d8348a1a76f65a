#pragma once
// Palette PNG (colour type 3, 8 bits) from a palette image, zlib-compressed.
#include <string>

#include "dataprep/render/image.h"

namespace mg {

std::string encode_png(const Image& img);
void write_png(const std::string& path, const Image& img);  // atomic

}  // namespace mg
