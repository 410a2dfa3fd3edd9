// How the process hands memory back: kept for reuse.
//
// A Navier-Stokes point at an adapted valve mesh allocates and frees a few
// hundred megabytes per factorisation (the sparse LU factors, the Jacobian and
// its pattern), and a loss-factor table factorises some thousands of times.
// glibc serves blocks above 128 kB to 32 MB as fresh mappings and returns them
// on free, so each factorisation first-touches its memory again, one page fault
// per 4 kB page. Served from the heap and kept there after free, the next
// factorisation reuses memory already mapped: an adaptive row of the table at
// 40 um takes about 40 % less time on a 2-core machine. Worker threads would
// each get an arena of their own, built of 64 MB heaps that glibc trims and
// unmaps on its own rule, so the same faults came back on threads (a table on
// 2 threads spent a tenth of its time in the kernel). One arena for every
// thread keeps that memory too; the threads allocate few, large blocks, so
// they hardly wait for its lock. Results do not change, only the time.
#pragma once

// Any C library header defines __GLIBC__ where glibc is the C library; tested
// before one is included, it is undefined and the setting silently a no-op.
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#endif

namespace microcomp {

/// Call once at program start, before any thread: every block comes from the
/// one heap of every thread (no per-block mappings, no per-thread arenas), and
/// up to 1 GB freed at its top is kept instead of being returned to the
/// system. True if glibc took all three settings; false (and nothing done)
/// outside Linux/glibc.
inline bool keep_freed_memory_for_reuse() {
#if defined(__linux__) && defined(__GLIBC__)
  constexpr int kKeptAtTop = 1 << 30;  // bytes
  return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_ARENA_MAX, 1) == 1 &&
         mallopt(M_TRIM_THRESHOLD, kKeptAtTop) == 1;
#else
  return false;
#endif
}

}  // namespace microcomp
