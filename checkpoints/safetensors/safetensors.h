#pragma once
// safetensors read (memory-mapped, zero-copy) and write. Format: 8-byte little-endian
// header length N, N bytes of JSON {name: {dtype, shape, data_offsets:[b,e]}, optional
// "__metadata__": {str: str}}, then the data buffer. The reader validates everything
// before any tensor is touched — length bounds (N <= 100 MB and inside the file), JSON,
// known dtype, shape x dtype size == e - b, spans inside the buffer, no overlaps — so a
// hostile file can cause an mg::Error (BadInput) naming the file and tensor, never an
// out-of-bounds read. No torch here: trainer/ wraps TensorViews with torch::from_blob.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mg {

enum class DType { BOOL, U8, I8, I16, U16, F16, BF16, I32, U32, F32, F64, I64, U64 };

const char* dtype_name(DType t);            // "F32", ...
size_t dtype_size(DType t);                 // bytes per element
// Parses "F32" etc.; throws mg::Error (BadInput) for an unknown code.
DType parse_dtype(const std::string& name);

struct TensorView {
  std::string name;
  DType dtype = DType::F32;
  std::vector<int64_t> shape;
  const uint8_t* data = nullptr;  // points into the mapping; valid while the file lives
  size_t nbytes = 0;
  int64_t numel() const;
};

class SafetensorsFile {
 public:
  // mmaps and validates `path`. Throws mg::Error (BadInput) on any problem.
  // The mapping is read-only and private; views stay valid while this object lives
  // (hold the shared_ptr). Truncating the file while it is mapped is not supported.
  static std::shared_ptr<SafetensorsFile> open(const std::string& path);
  ~SafetensorsFile();
  SafetensorsFile(const SafetensorsFile&) = delete;
  SafetensorsFile& operator=(const SafetensorsFile&) = delete;

  const std::string& path() const { return path_; }
  const std::vector<TensorView>& tensors() const { return tensors_; }
  const TensorView* find(const std::string& name) const;   // nullptr if absent
  // Throws mg::Error (BadInput) "missing tensor NAME" naming the file.
  const TensorView& get(const std::string& name) const;
  const std::map<std::string, std::string>& metadata() const { return metadata_; }

 private:
  SafetensorsFile() = default;
  std::string path_;
  void* map_ = nullptr;
  size_t map_size_ = 0;
  std::vector<TensorView> tensors_;
  std::map<std::string, size_t> index_;
  std::map<std::string, std::string> metadata_;
};

// Validates a header and computes the tensor table from raw bytes (used by open() and
// by the fuzz target). `file_size` is the whole file's size.
// Besides the checks listed at the top, the spans must tile the data buffer exactly
// (sorted by offset: no gap, no overlap, nothing after the last tensor), as the
// reference Rust reader demands; the JSON must be valid UTF-8.
struct ParsedHeader {
  uint64_t header_len = 0;
  // Sorted by name. data is nullptr here (no buffer yet): spans[i] is tensors[i]'s
  // byte range, and tensors[i].nbytes == spans[i].second - spans[i].first.
  std::vector<TensorView> tensors;
  std::vector<std::pair<uint64_t, uint64_t>> spans;  // [begin, end) within the buffer
  std::map<std::string, std::string> metadata;
  // File offset of the data buffer: 8 + header_len.
  uint64_t data_start() const { return 8 + header_len; }
};
// Upper bound on the JSON header (the reference reader's cap).
constexpr uint64_t kMaxSafetensorsHeader = 100u * 1000u * 1000u;
ParsedHeader parse_safetensors_header(const uint8_t* bytes, size_t file_size,
                                      const std::string& source);

class SafetensorsWriter {
 public:
  // Copies nothing until write(): `data` must stay valid until then.
  void add(const std::string& name, DType dtype, const std::vector<int64_t>& shape,
           const void* data, size_t nbytes);
  void set_metadata(const std::string& key, const std::string& value);
  // Writes atomically (temp + fsync + rename); header padded to 8 bytes; metadata
  // always contains "format": "pt".
  void write(const std::string& path) const;

 private:
  struct Entry { std::string name; DType dtype; std::vector<int64_t> shape; const void* data; size_t nbytes; };
  std::vector<Entry> entries_;
  std::map<std::string, std::string> metadata_;
};

// A Hugging Face weight folder: `model.safetensors`, or shards listed by
// `model.safetensors.index.json` (every shard must exist and every mapped tensor must be
// in its shard). Lookup by tensor name across shards.
class WeightSet {
 public:
  // Throws mg::Error (BadInput) naming the folder/shard/tensor on any problem.
  static WeightSet open_dir(const std::string& dir);
  const TensorView* find(const std::string& name) const;
  const TensorView& get(const std::string& name) const;
  std::vector<std::string> names() const;   // sorted
  uint64_t total_bytes() const;             // sum of every tensor's nbytes
  const std::string& dir() const { return dir_; }
  // The opened files (one, or one per shard), to reach their metadata().
  const std::vector<std::shared_ptr<SafetensorsFile>>& files() const { return files_; }
  // Path of the file that holds `view` (one of this set's views), "" if none.
  std::string file_of(const TensorView& view) const;

 private:
  std::string dir_;
  std::vector<std::shared_ptr<SafetensorsFile>> files_;
  std::map<std::string, const TensorView*> by_name_;
};

}  // namespace mg
