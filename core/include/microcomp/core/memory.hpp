// How the process hands memory back: kept for reuse.
//
// A Navier-Stokes point at an adapted valve mesh allocates and frees a few
// hundred megabytes per factorisation (the sparse LU factors, the Jacobian and
// its pattern), and a loss-factor table factorises some thousands of times.
// glibc serves blocks above 128 kB to 32 MB as fresh mappings and returns them
// on free, so each factorisation first-touches its memory again, one page fault
// per 4 kB page. Served from the heap and kept there after free, the next
// factorisation reuses memory already mapped: an adaptive row of the table at
// 40 um takes about 40 % less time on a 2-core machine. Results do not change,
// only the time.
//
// Worker threads keep their own arenas. A thread arena is built of 64 MB heaps
// and maps any larger block on its own whatever M_MMAP_MAX says, and it unmaps
// a heap that falls empty and maps a new one when it needs it again, whatever
// M_TRIM_THRESHOLD says (two rows of the table on threads mapped 116 heaps and
// unmapped 88). So factorisations on threads still fault pages in. One
// arena for every thread would keep those too (the default table on 2 threads
// spent 10 % of its CPU time in the kernel, 1.5 % with one arena), but the
// threads' small blocks then sit side by side and share cache lines: the
// lumped performance curve on 2 threads took 30 % longer. So each program
// chooses: one whose threads each factorise big matrices and do little else
// (the loss-factor table: 77 s -> 71 s on 2 cores) shares the one heap, the
// others keep an arena per thread.
#pragma once

// Any C library header defines __GLIBC__ where glibc is the C library; tested
// before one is included, it is undefined and the setting silently a no-op.
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#endif

namespace microcomp {

/// Call once at program start, before any thread: every block comes from a
/// heap (no per-block mappings, but see above for threads), and up to 1 GB
/// freed at a heap's top is kept instead of being returned to the system.
/// True if glibc took both settings; false (and nothing done) outside
/// Linux/glibc.
inline bool keep_freed_memory_for_reuse() {
#if defined(__linux__) && defined(__GLIBC__)
  constexpr int kKeptAtTop = 1 << 30;  // bytes
  return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, kKeptAtTop) == 1;
#else
  return false;
#endif
}

/// Call before the worker threads start, in a program whose threads each
/// factorise big sparse matrices: every thread then allocates from the main
/// heap, which keeps what they free for reuse (see above), instead of from an
/// arena of its own. A thread that already has an arena keeps it. True if
/// glibc took the setting; false (and nothing done) outside Linux/glibc.
inline bool share_one_heap_between_threads() {
#if defined(__linux__) && defined(__GLIBC__)
  return mallopt(M_ARENA_MAX, 1) == 1;
#else
  return false;
#endif
}

}  // namespace microcomp
