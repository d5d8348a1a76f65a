// Memory-mapped safetensors reader: the whole file is mapped read-only, the header is
// validated by parse_safetensors_header(), and each TensorView points into the mapping
// (zero copy; pages are read on first touch and shared between processes).
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"

namespace mg {

std::shared_ptr<SafetensorsFile> SafetensorsFile::open(const std::string& path) {
  std::shared_ptr<SafetensorsFile> f(new SafetensorsFile());
  f->path_ = path;
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw bad_input(std::string("cannot open: ") + std::strerror(errno)).file(path);
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw bad_input("not a regular file").file(path);
  }
  const size_t size = size_t(st.st_size);
  if (size < 8) {
    ::close(fd);
    throw bad_input("file of " + std::to_string(size) +
                    " bytes is too small for a safetensors header").file(path);
  }
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  int map_errno = errno;
  ::close(fd);  // the mapping keeps the file open
  if (map == MAP_FAILED)
    throw bad_input(std::string("cannot mmap: ") + std::strerror(map_errno)).file(path);
  f->map_ = map;  // owned from here: the destructor unmaps, also if parsing throws
  f->map_size_ = size;

  const uint8_t* base = static_cast<const uint8_t*>(map);
  ParsedHeader h = parse_safetensors_header(base, size, path);
  const uint8_t* buffer = base + h.data_start();
  f->tensors_ = std::move(h.tensors);
  for (size_t i = 0; i < f->tensors_.size(); ++i) {
    f->tensors_[i].data = buffer + h.spans[i].first;
    f->index_.emplace(f->tensors_[i].name, i);
  }
  f->metadata_ = std::move(h.metadata);
  return f;
}

SafetensorsFile::~SafetensorsFile() {
  if (map_) ::munmap(map_, map_size_);
}

const TensorView* SafetensorsFile::find(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : &tensors_[it->second];
}

const TensorView& SafetensorsFile::get(const std::string& name) const {
  const TensorView* t = find(name);
  if (!t) throw bad_input("missing tensor " + name).file(path_);
  return *t;
}

}  // namespace mg
