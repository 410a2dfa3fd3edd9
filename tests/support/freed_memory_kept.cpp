// Linked into every test and benchmark program: they run the solvers as the
// microcomp program does, with freed memory kept for reuse (core/memory.hpp).
#include "microcomp/core/memory.hpp"

namespace {
const bool kFreedMemoryKept = microcomp::keep_freed_memory_for_reuse();
}  // namespace
