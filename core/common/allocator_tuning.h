// Heap settings for programs that repeat many runs (sweeps, benchmarks): every run allocates its
// flight log and estimate series (a few MB of vectors) and frees them at the end. With glibc's
// default malloc, large blocks are mmap'ed and unmapped, and the top of each thread's heap is
// trimmed back to the kernel, so the next run faults the same memory back in page by page (about
// 200,000 page faults and 20 % of the wall time of the study sweep; docs/performance.md). Fixing
// the mmap threshold at 32 MB and the trim threshold at 256 MB keeps freed memory in the process
// for reuse. The memory held is bounded by the largest working set of the threads, not by the
// number of runs. No effect (and no error) with another C library.
#pragma once

namespace aerosens {

// Call once at program start, before threads are created.
void TuneAllocatorForRepeatedRuns();

}  // namespace aerosens
