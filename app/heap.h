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
// 11 MB each). Each fresh 4 KiB page costs a page fault, which is dear on a virtual machine
// (analyze of a 1280x960 pair: 76k faults, half a second of system time). So:
// - blocks up to glibc's mmap ceiling (32 MB) come from the heap, which is not trimmed, so a
//   freed image is reused by the next one instead of being faulted in again;
// - one arena for every thread, so what the right image's thread frees is reused by later
//   stages on other threads (small blocks still go through each thread's cache);
// - `reserve_bytes` of heap are reserved up front (address space only, nothing is touched)
//   and advised with MADV_HUGEPAGE, so the images in it fault in 2 MiB at a time (and need
//   fewer TLB entries). Where transparent huge pages are off, that advice does nothing.
// Numerical results do not depend on any of it.
HeapSetup PrepareHeap(std::size_t reserve_bytes = std::size_t{1} << 30);

}  // namespace ecvgrasp
