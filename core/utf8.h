#pragma once
// UTF-8 validity as RFC 3629 defines it: overlong forms, UTF-16 surrogates (U+D800 ..
// U+DFFF) and code points past U+10FFFF are invalid. Every text the project writes into
// a format that promises UTF-8 (JSON, HDF5 UTF-8 strings) is checked with these.
#include <cstddef>
#include <cstdint>
#include <string>

namespace mg {

// Length (1..4) of the valid UTF-8 sequence that starts at s[i] (i < n), or 0 when the
// bytes there are not one.
size_t utf8_sequence_length(const unsigned char* s, size_t i, size_t n);

// Byte offset of the first invalid sequence of `s`, or std::string::npos when all of it
// is valid UTF-8.
size_t first_invalid_utf8(const char* s, size_t n);
inline size_t first_invalid_utf8(const std::string& s) { return first_invalid_utf8(s.data(), s.size()); }
inline bool is_valid_utf8(const std::string& s) { return first_invalid_utf8(s) == std::string::npos; }

// `s` with every byte that is not part of a valid sequence written as \xNN, so that a
// message quoting bad text is itself valid UTF-8.
std::string escape_invalid_utf8(const std::string& s);

// Appends the UTF-8 encoding of code point `cp` (<= U+10FFFF, not a surrogate).
void append_utf8(std::string& out, uint32_t cp);

// Throws mg::Error (BadInput) naming `file` and `line` (1-based) when `text`, a line of
// a text file, is not valid UTF-8: the message quotes it with the bad bytes escaped.
void require_utf8_line(const std::string& text, const std::string& file, int64_t line);

}  // namespace mg
