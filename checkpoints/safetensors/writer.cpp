// safetensors writer: tensors are laid out in the order they were added, the JSON
// header is padded with spaces so the data buffer starts 8-byte aligned, and the file
// appears atomically (temp + fsync + rename).
#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_writer.h"
#include "core/json.h"

namespace mg {

void SafetensorsWriter::add(const std::string& name, DType dtype,
                            const std::vector<int64_t>& shape, const void* data, size_t nbytes) {
  if (name == "__metadata__") throw internal_error("tensor name __metadata__ is reserved");
  for (const Entry& e : entries_)
    if (e.name == name) throw internal_error("tensor " + name + " added twice");
  uint64_t need = dtype_size(dtype);
  for (int64_t d : shape)
    if (d < 0 || __builtin_mul_overflow(need, uint64_t(d), &need) || need > uint64_t(INT64_MAX))
      throw internal_error("tensor " + name + ": bad shape");
  if (need != nbytes)
    throw internal_error("tensor " + name + ": shape and dtype need " + std::to_string(need) +
                         " bytes, got " + std::to_string(nbytes));
  if (nbytes > 0 && !data) throw internal_error("tensor " + name + ": null data");
  entries_.push_back({name, dtype, shape, data, nbytes});
}

void SafetensorsWriter::set_metadata(const std::string& key, const std::string& value) {
  if (key == "format" && value != "pt")
    throw internal_error("safetensors metadata \"format\" is always \"pt\"");
  metadata_[key] = value;
}

void SafetensorsWriter::write(const std::string& path) const {
  Json header = Json::object();
  Json meta = Json::object();
  for (const auto& [k, v] : metadata_) meta[k] = v;
  meta["format"] = "pt";
  header["__metadata__"] = meta;
  uint64_t offset = 0;
  for (const Entry& e : entries_) {
    Json shape = Json::array();
    for (int64_t d : e.shape) shape.push_back(Json(d));
    Json entry = Json::object();
    entry["dtype"] = dtype_name(e.dtype);
    entry["shape"] = shape;
    entry["data_offsets"] = Json(Json::Array{Json(offset), Json(offset + e.nbytes)});
    header[e.name] = entry;
    offset += e.nbytes;
  }
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');
  if (text.size() > kMaxSafetensorsHeader)  // readers (ours and the reference) refuse it
    throw internal_error("safetensors header of " + std::to_string(text.size()) +
                         " bytes exceeds the 100 MB readers accept").file(path);
  uint8_t len[8];
  for (int i = 0; i < 8; ++i) len[i] = uint8_t(uint64_t(text.size()) >> (8 * i));

  write_atomically(path, [&](const std::string& tmp) {
    FileWriter out(tmp);
    out.write(len, 8);
    out.write(text);
    for (const Entry& e : entries_) out.write(e.data, e.nbytes);
    out.close();
  });
}

}  // namespace mg
