// SPDX-License-Identifier: MIT
// Process-wide malloc set-up for the image stages, called first thing in main().
#pragma once

#include <cstddef>

namespace ecvgrasp {

// What PrepareHeap did, for tests and the curious.
struct HeapSetup {
  bool huge_pages = false;   // a reserved part of the heap is advised onto transparent huge pages
  std::size_t reserved = 0;  // bytes of that part
};

// The stages allocate, fill and free images of megabytes (a 1280x960 pair's DFT spectra are
// 11 MB each) and many small blocks from several threads at once. Each fresh 4 KiB page costs a
// page fault, which is dear on a virtual machine (analyze of a 1280x960 pair: 76k faults, half a
// second of system time). So `reserve_bytes` of address space are reserved up front (nothing is
// touched) and advised with MADV_HUGEPAGE, so the images in it fault in 2 MiB at a time (and
// need fewer TLB entries); where transparent huge pages are off, that advice does nothing.
// - With tcmalloc (ECVGRASP_WITH_TCMALLOC: the ecvgrasp executable links it, see the top
//   CMakeLists.txt) the reserve is one freed span tcmalloc carves the later blocks from, and
//   freed memory is never handed back to the system. Its per-thread caches need no lock.
// - With glibc's malloc (sanitizer builds, -DECVGRASP_TCMALLOC=OFF): blocks up to glibc's mmap
//   ceiling (32 MB) come from the heap, which is not trimmed, so a freed image is reused by the
//   next one; one arena for every thread, so what the right image's thread frees is reused by
//   later stages on other threads (at the price of one lock for all threads); the reserve is the
//   heap's free top.
// Numerical results do not depend on any of it.
HeapSetup PrepareHeap(std::size_t reserve_bytes = std::size_t{1} << 30);

}  // namespace ecvgrasp
