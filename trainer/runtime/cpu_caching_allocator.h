#pragma once
// A caching CPU allocator for libtorch.
//
// Why: every training step allocates the same large activations again (a (B*T, 32k)
// logits chunk, (B, nH, T, T) scores, 512-wide conv activations). glibc serves blocks
// over its mmap threshold with a fresh mmap each time, so every step pays page faults
// that zero those pages: on the LoRA benchmark a large share of the step went to the
// kernel (bench/README.md). This allocator keeps freed blocks of 64 KiB and more in size
// classes (8 per power of two, so at most 12.5% slack) and hands them out again; smaller ones
// go straight to the system allocator, which already caches them well.
//
// The cache holds at most `limit` free bytes (default a quarter of physical memory,
// divided among the node's mpirun or srun ranks; MG_CPU_CACHE_MB overrides); beyond it the
// largest free blocks go back to the system.
// MG_CPU_ALLOCATOR=system keeps libtorch's default allocator.
#include <cstddef>
#include <cstdint>

namespace mg {

struct CpuCacheStats {
  uint64_t hits = 0, misses = 0;  // cacheable requests served from / not from the cache
  uint64_t cached_bytes = 0;      // free bytes held now
  uint64_t live_bytes = 0;        // bytes handed out and not yet freed (cacheable classes)
};

// Installs the allocator as libtorch's CPU allocator (idempotent; honours
// MG_CPU_ALLOCATOR / MG_CPU_CACHE_MB). Returns false when MG_CPU_ALLOCATOR=system.
bool install_cpu_caching_allocator();

// Size class of a request of n bytes: n itself below 64 KiB, else n rounded up to
// 1/8 of its power of two.
std::size_t cpu_cache_size_class(std::size_t n);

CpuCacheStats cpu_cache_stats();
// Returns every free cached block to the system (e.g. between pipeline stages).
void cpu_cache_release();
// Free-byte limit of the cache (tests use a small one).
void set_cpu_cache_limit(uint64_t bytes);

}  // namespace mg
