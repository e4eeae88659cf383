// The allocator of a process that codes frame after frame.
//
// Every frame the encoder and the receiver allocate planes of megabytes (census codes, costs,
// disparities, decoded pictures, eye images) and free them again. glibc's allocator serves
// blocks above its mmap threshold (128 KiB at first, raised toward 32 MiB as such blocks are
// freed) with fresh mappings and returns the top of its heap to the system beyond the trim
// threshold, so each frame's planes come back as fresh pages, and the first touch of a fresh
// page is a page fault: on the 2-core virtual machines the project is measured on, about
// 10 µs each, 40 ms for a 16 MB plane. Keeping freed memory for reuse took a 1080p `live`
// encode from 1.43 to 1.17 s a pair and a decoded 1080p stereo unit from 23 to 17 ms
// (docs/benchmarks.md). Blocks above 32 MiB (the threshold's largest value), as the semi-global
// aggregation's two sums over a wide disparity range (58 MB each on EuRoC), were still mapped
// afresh every frame; taking them from the heap too cut EuRoC's densification by 8%
// (docs/encoder_presets.md), for 3.5% more peak memory.
#pragma once

namespace stereocast {

// Asks the C library to keep the memory the process frees for its next allocations: every
// block comes from the heap (none is mapped on its own), and up to 1 GiB of free heap stays
// mapped. The tools and
// the benchmarks call it first thing; the library never does (it sets the allocator of the
// whole process), so an application that codes or renders frame after frame may call it
// itself. Does nothing where the C library is not glibc. Results never depend on it.
void keep_freed_memory();

}  // namespace stereocast
