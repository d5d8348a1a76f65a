#include "core/utf8.h"

#include <cstdint>
#include <cstdio>

#include "core/error.h"

namespace mg {

size_t utf8_sequence_length(const unsigned char* s, size_t i, size_t n) {
  const unsigned char c = s[i];
  if (c < 0x80) return 1;
  // 0x80..0xC1 never start a sequence (continuation bytes, overlong 2-byte forms).
  const size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
  if (len == 0 || c > 0xF4 || i + len > n) return 0;
  uint32_t cp = c & (0x7F >> len);
  for (size_t k = 1; k < len; ++k) {
    if ((s[i + k] & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (s[i + k] & 0x3F);
  }
  if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return 0;
  if (cp >= 0xD800 && cp <= 0xDFFF) return 0;
  return len;
}

size_t first_invalid_utf8(const char* s, size_t n) {
  const auto* u = reinterpret_cast<const unsigned char*>(s);
  for (size_t i = 0; i < n;) {
    const size_t len = utf8_sequence_length(u, i, n);
    if (len == 0) return i;
    i += len;
  }
  return std::string::npos;
}

std::string escape_invalid_utf8(const std::string& s) {
  const auto* u = reinterpret_cast<const unsigned char*>(s.data());
  std::string out;
  for (size_t i = 0; i < s.size();) {
    const size_t len = utf8_sequence_length(u, i, s.size());
    if (len > 0) {
      out.append(s, i, len);
      i += len;
      continue;
    }
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02X", u[i]);
    out += buf;
    ++i;
  }
  return out;
}

void require_utf8_line(const std::string& text, const std::string& file, int64_t line) {
  const size_t bad = first_invalid_utf8(text);
  if (bad == std::string::npos) return;
  throw bad_input("not valid UTF-8 (byte " + std::to_string(bad + 1) + " of the line): \"" +
                  escape_invalid_utf8(text) + "\"")
      .file(file)
      .row(line)
      .hint("text files are read as UTF-8: convert this one, e.g. iconv -f latin1 -t utf-8");
}

void append_utf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += char(cp);
  } else if (cp < 0x800) {
    out += char(0xC0 | (cp >> 6));
    out += char(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += char(0xE0 | (cp >> 12));
    out += char(0x80 | ((cp >> 6) & 0x3F));
    out += char(0x80 | (cp & 0x3F));
  } else {
    out += char(0xF0 | (cp >> 18));
    out += char(0x80 | ((cp >> 12) & 0x3F));
    out += char(0x80 | ((cp >> 6) & 0x3F));
    out += char(0x80 | (cp & 0x3F));
  }
}

}  // namespace mg
