#include "dataprep/render/png_writer.h"

#include <zlib.h>

#include "core/atomic_file.h"
#include "core/error.h"

namespace mg {
namespace {

void put32(std::string& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out += char((v >> s) & 0xff);
}

void chunk(std::string& out, const char* type, const std::string& data) {
  put32(out, uint32_t(data.size()));
  std::string body = std::string(type, 4) + data;
  out += body;
  put32(out, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
}

}  // namespace

std::string encode_png(const Image& img) {
  std::string out = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put32(ihdr, uint32_t(img.width));
  put32(ihdr, uint32_t(img.height));
  ihdr += std::string("\x08\x03\x00\x00\x00", 5);
  chunk(out, "IHDR", ihdr);
  std::string plte;
  for (const Rgb& c : render_palette()) plte.append(reinterpret_cast<const char*>(c.data()), 3);
  chunk(out, "PLTE", plte);
  std::string raw;
  raw.reserve(size_t(img.height) * (img.width + 1));
  for (int y = 0; y < img.height; ++y) {
    raw += char(0);  // filter type None
    raw.append(reinterpret_cast<const char*>(&img.pixels[size_t(y) * img.width]), img.width);
  }
  uLongf len = compressBound(uLong(raw.size()));
  std::string z(len, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&z[0]), &len, reinterpret_cast<const Bytef*>(raw.data()),
                uLong(raw.size()), 6) != Z_OK)
    throw internal_error("png: zlib compression failed");
  z.resize(len);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", "");
  return out;
}

void write_png(const std::string& path, const Image& img) {
  write_file_atomically(path, encode_png(img));
}

}  // namespace mg
