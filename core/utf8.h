#pragma once
// UTF-8 validation for text that users give us (configs, captions, prompts): a byte
// sequence that is not UTF-8 is refused where it enters, naming where it is, instead of
// travelling on to a reader (h5py, a JSON parser) that cannot read it.
#include <cstddef>
#include <string_view>

namespace mg {

// Offset of the first byte that does not start or continue a well-formed UTF-8 sequence
// (overlong forms, surrogates and code points above U+10FFFF are not well-formed);
// std::string_view::npos when all of `text` is UTF-8.
size_t invalid_utf8_offset(std::string_view text);

}  // namespace mg
