#pragma once
// Standard base64 (RFC 4648, with '=' padding), for binary data inside text files.
#include <cstddef>
#include <string>

namespace mg {

std::string base64_encode(const void* data, size_t bytes);

}  // namespace mg
