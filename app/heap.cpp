// SPDX-License-Identifier: MIT
#include "app/heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#ifdef ECVGRASP_WITH_TCMALLOC
#include <gperftools/malloc_extension.h>
#endif

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstdlib>

namespace ecvgrasp {

namespace {

constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;

// Advises [begin rounded up to a huge page, end) onto transparent huge pages and records it.
[[maybe_unused]] HeapSetup AdviseHugePages(std::uintptr_t begin, std::uintptr_t end) {
  HeapSetup setup;
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  if (end > first && madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE) == 0) {
    setup.huge_pages = true;
    setup.reserved = end - first;
  }
  return setup;
}

}  // namespace

HeapSetup PrepareHeap(std::size_t reserve_bytes) {
  HeapSetup setup;
#ifdef ECVGRASP_WITH_TCMALLOC
  // tcmalloc is the allocator (the executable links it): glibc's malloc is not used, so none of
  // its settings below apply. Freed spans stay mapped for the next image instead of being given
  // back to the system (and faulted in again).
  MallocExtension::instance()->SetMemoryReleaseRate(0);
  if (reserve_bytes == 0) return setup;
  // One block of the reserve's size (address space only, nothing is touched), advised and freed
  // again: tcmalloc keeps it as one free span and carves the later blocks out of it.
  void* block = std::malloc(reserve_bytes);
  if (block == nullptr) return setup;
  const auto begin = reinterpret_cast<std::uintptr_t>(block);
  setup = AdviseHugePages(begin, (begin + reserve_bytes) & ~(kHugePage - 1));
  std::free(block);
  return setup;
#else
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // bytes: glibc's upper bound for the threshold
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // The sanitizers' allocators own malloc; the heap below is not theirs.
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  static_cast<void>(reserve_bytes);
  return setup;
#else
  // Never trim below the reserve: it is freed once below and must stay the heap's top.
  const std::size_t trim = reserve_bytes + (std::size_t{512} << 20);
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(std::min<std::size_t>(trim, INT_MAX)));
  if (reserve_bytes == 0 || trim > INT_MAX) return setup;
  // One block of the reserve's size from the heap (mmap off for this one call), freed again:
  // the heap's free top now spans it, untouched.
  mallopt(M_MMAP_MAX, 0);
  void* block = std::malloc(reserve_bytes);
  mallopt(M_MMAP_MAX, 65536);  // glibc's default
  if (block == nullptr) return setup;
  const auto begin = reinterpret_cast<std::uintptr_t>(block);
  std::free(block);
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  // The block must be where the heap grew (a preloaded allocator may put it elsewhere).
  if (end == static_cast<std::uintptr_t>(-1) || end < begin || end - begin < reserve_bytes ||
      end - begin > 2 * reserve_bytes) {
    return setup;
  }
  return AdviseHugePages(begin, end);
#endif
#endif
}

}  // namespace ecvgrasp
