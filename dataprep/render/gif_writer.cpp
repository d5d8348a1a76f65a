#include "dataprep/render/gif_writer.h"

#include <cstring>

#include "core/atomic_file.h"
#include "core/error.h"

namespace mg {
namespace {

constexpr int kMinCodeSize = 4;  // 16 palette entries
constexpr int kMaxCode = 4096;

void put16(std::string& out, int v) {
  out += char(v & 0xff);
  out += char((v >> 8) & 0xff);
}

// LSB-first bit packer emitting GIF data sub-blocks of at most 255 bytes.
class BitWriter {
 public:
  explicit BitWriter(std::string& out) : out_(out) {}
  void write(int code, int bits) {
    acc_ |= uint32_t(code) << nbits_;
    nbits_ += bits;
    while (nbits_ >= 8) { byte(uint8_t(acc_ & 0xff)); acc_ >>= 8; nbits_ -= 8; }
  }
  void finish() {
    if (nbits_ > 0) byte(uint8_t(acc_ & 0xff));
    flush_block();
    out_ += char(0);  // block terminator
  }

 private:
  void byte(uint8_t b) {
    block_[len_++] = b;
    if (len_ == 255) flush_block();
  }
  void flush_block() {
    if (len_ == 0) return;
    out_ += char(len_);
    out_.append(reinterpret_cast<const char*>(block_), len_);
    len_ = 0;
  }
  std::string& out_;
  uint32_t acc_ = 0;
  int nbits_ = 0;
  uint8_t block_[255];
  int len_ = 0;
};

// LZW over 4-bit symbols. The code size grows when the next free code passes 2^size
// (the decoder adds its entries one code later, hence the +1).
void lzw_encode(const std::vector<uint8_t>& pixels, std::string& out) {
  const int clear = 1 << kMinCodeSize, eoi = clear + 1;
  std::vector<int16_t> table(size_t(kMaxCode) * 16, -1);  // (prefix code, symbol) -> code
  int next = eoi + 1, size = kMinCodeSize + 1;
  BitWriter bits(out);
  out += char(kMinCodeSize);
  bits.write(clear, size);
  int prefix = pixels[0];
  for (size_t i = 1; i < pixels.size(); ++i) {
    const int k = pixels[i];
    int16_t& slot = table[size_t(prefix) * 16 + k];
    if (slot >= 0) { prefix = slot; continue; }
    bits.write(prefix, size);
    if (next < kMaxCode) {
      slot = int16_t(next++);
      if (next == (1 << size) + 1 && size < 12) ++size;
    } else {
      bits.write(clear, size);
      std::fill(table.begin(), table.end(), int16_t(-1));
      next = eoi + 1;
      size = kMinCodeSize + 1;
    }
    prefix = k;
  }
  bits.write(prefix, size);
  bits.write(eoi, size);
  bits.finish();
}

}  // namespace

std::string encode_gif(const std::vector<Image>& frames, int delay_cs) {
  if (frames.empty()) throw internal_error("encode_gif: no frames");
  const int w = frames[0].width, h = frames[0].height;
  std::string out = "GIF89a";
  put16(out, w);
  put16(out, h);
  out += char(0xF0 | (kMinCodeSize - 1));  // global table of 2^4 entries
  out += char(0);
  out += char(0);
  const auto& pal = render_palette();
  for (int i = 0; i < 16; ++i) {
    Rgb c = i < int(pal.size()) ? pal[i] : Rgb{0, 0, 0};
    out.append(reinterpret_cast<const char*>(c.data()), 3);
  }
  out += std::string("\x21\xFF\x0BNETSCAPE2.0\x03\x01\x00\x00\x00", 19);  // loop forever
  for (const Image& f : frames) {
    if (f.width != w || f.height != h) throw internal_error("encode_gif: frame sizes differ");
    out += std::string("\x21\xF9\x04\x04", 4);  // graphic control: keep previous frame
    put16(out, delay_cs);
    out += char(0);
    out += char(0);
    out += char(0x2C);
    put16(out, 0);
    put16(out, 0);
    put16(out, w);
    put16(out, h);
    out += char(0);
    lzw_encode(f.pixels, out);
  }
  out += char(0x3B);
  return out;
}

void write_gif(const std::string& path, const std::vector<Image>& frames, int delay_cs) {
  write_file_atomically(path, encode_gif(frames, delay_cs));
}

}  // namespace mg
