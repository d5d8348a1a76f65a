// Caching CPU allocator: size-classed free lists in front of posix_memalign.
#include "trainer/runtime/cpu_caching_allocator.h"

#include <c10/core/Allocator.h>
#include <c10/core/CPUAllocator.h>
#include <sys/mman.h>
#include <torch/version.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <string>

// libtorch 2.3 made Allocator::allocate non-const and copy_data pure virtual.
#if TORCH_VERSION_MAJOR > 2 || (TORCH_VERSION_MAJOR == 2 && TORCH_VERSION_MINOR >= 3)
#define MG_ALLOCATE_CONST
#define MG_ALLOCATOR_COPY_DATA 1
#else
#define MG_ALLOCATE_CONST const
#define MG_ALLOCATOR_COPY_DATA 0
#endif

namespace mg {
namespace {

constexpr std::size_t kAlign = 64;             // libtorch's CPU alignment (gAlignment)
constexpr std::size_t kHeader = kAlign;        // class size stored in front of the data
constexpr std::size_t kMinCached = 64 * 1024;  // below this glibc's bins do well already
constexpr std::size_t kHugePage = 2 * 1024 * 1024;

class CachingCpuAllocator final : public c10::Allocator {
 public:
  CachingCpuAllocator() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    limit_ = pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) / 4 : uint64_t(4) << 30;
    // Ranks started on one node (mpirun, or srun) share its memory.
    for (const char* var : {"OMPI_COMM_WORLD_LOCAL_SIZE", "SLURM_NTASKS_PER_NODE"})
      if (const char* local = std::getenv(var)) {
        limit_ /= uint64_t(std::max(1L, std::atol(local)));
        break;
      }
    if (const char* mb = std::getenv("MG_CPU_CACHE_MB")) {
      char* end = nullptr;
      const unsigned long long v = std::strtoull(mb, &end, 10);
      if (end != mb && *end == '\0') limit_ = uint64_t(v) << 20;
      else std::fprintf(stderr, "warning: MG_CPU_CACHE_MB=%s is not a number of MiB; using the default\n", mb);
    }
  }

  c10::DataPtr allocate(std::size_t n) MG_ALLOCATE_CONST override {
    if (n == 0) return {nullptr, nullptr, &release, c10::Device(c10::DeviceType::CPU)};
    void* p = const_cast<CachingCpuAllocator*>(this)->take(cpu_cache_size_class(n));
    return {p, p, &release, c10::Device(c10::DeviceType::CPU)};
  }
  c10::DeleterFnPtr raw_deleter() const override { return &release; }
#if MG_ALLOCATOR_COPY_DATA
  void copy_data(void* dest, const void* src, std::size_t count) const override { default_copy_data(dest, src, count); }
#endif

  static void release(void* p) {
    if (p) instance().give_back(p);
  }
  static CachingCpuAllocator& instance() {
    static auto* a = new CachingCpuAllocator();  // never destroyed: tensors may outlive statics
    return *a;
  }

  CpuCacheStats stats() {
    std::lock_guard<std::mutex> lock(mu_);
    return stats_;
  }
  void set_limit(uint64_t bytes) {
    std::lock_guard<std::mutex> lock(mu_);
    limit_ = bytes;
    trim_locked(0);
  }
  void release_all() {
    std::lock_guard<std::mutex> lock(mu_);
    trim_locked(UINT64_MAX);
  }

 private:
  static std::size_t& size_of(void* p) { return *reinterpret_cast<std::size_t*>(static_cast<char*>(p) - kHeader); }

  void* take(std::size_t cls) {
    if (cls >= kMinCached) {
      std::lock_guard<std::mutex> lock(mu_);
      auto it = free_.find(cls);
      if (it != free_.end()) {
        void* p = it->second;
        free_.erase(it);
        stats_.cached_bytes -= cls;
        stats_.live_bytes += cls;
        ++stats_.hits;
        return p;
      }
      ++stats_.misses;
      stats_.live_bytes += cls;
    }
    // Large blocks start on a huge-page boundary and ask for transparent huge pages
    // (THP is often in "madvise" mode): one fault per 2 MiB, and fewer TLB misses.
    const bool huge = cls >= kHugePage;
    const std::size_t align = huge ? kHugePage : kAlign;
    void* base = nullptr;
    if (posix_memalign(&base, align, cls + kHeader) != 0) {
      release_all();  // a full cache may be what stands in the way
      if (posix_memalign(&base, align, cls + kHeader) != 0) throw std::bad_alloc();
    }
    if (huge) madvise(base, (cls + kHeader) / kHugePage * kHugePage, MADV_HUGEPAGE);
    void* p = static_cast<char*>(base) + kHeader;
    size_of(p) = cls;
    return p;
  }

  void give_back(void* p) {
    const std::size_t cls = size_of(p);
    if (cls >= kMinCached) {
      std::lock_guard<std::mutex> lock(mu_);
      stats_.live_bytes -= cls;
      if (cls <= limit_) {
        trim_locked(cls);
        free_.emplace(cls, p);
        stats_.cached_bytes += cls;
        return;
      }
    }
    std::free(static_cast<char*>(p) - kHeader);
  }

  // Frees the largest cached blocks until `incoming` more bytes fit under the limit.
  void trim_locked(uint64_t incoming) {
    while (!free_.empty() && (incoming == UINT64_MAX || stats_.cached_bytes + incoming > limit_)) {
      auto it = std::prev(free_.end());
      stats_.cached_bytes -= it->first;
      std::free(static_cast<char*>(it->second) - kHeader);
      free_.erase(it);
    }
  }

  std::mutex mu_;
  std::multimap<std::size_t, void*> free_;  // class size -> free block
  CpuCacheStats stats_;
  uint64_t limit_;
};

}  // namespace

std::size_t cpu_cache_size_class(std::size_t n) {
  if (n < kMinCached) return (n + kAlign - 1) / kAlign * kAlign;
  std::size_t pow2 = kMinCached;
  while (pow2 * 2 <= n) pow2 *= 2;
  const std::size_t step = pow2 / 8;
  return (n + step - 1) / step * step;
}

bool install_cpu_caching_allocator() {
  const char* mode = std::getenv("MG_CPU_ALLOCATOR");
  if (mode && std::string(mode) == "system") return false;
  static const bool installed = [] {
    c10::SetCPUAllocator(&CachingCpuAllocator::instance(), /*priority=*/1);
    return true;
  }();
  return installed;
}

CpuCacheStats cpu_cache_stats() { return CachingCpuAllocator::instance().stats(); }
void cpu_cache_release() { CachingCpuAllocator::instance().release_all(); }
void set_cpu_cache_limit(uint64_t bytes) { CachingCpuAllocator::instance().set_limit(bytes); }

}  // namespace mg
