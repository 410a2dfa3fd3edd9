// The memory setting every program and test runs with (core/memory.hpp). Its
// header comes first here on purpose: the setting must hold whatever a file
// includes before it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <thread>

#include "microcomp/core/memory.hpp"

#if defined(__linux__) && defined(__GLIBC__)
// A 64 MB block, by glibc's default served as a mapping of its own (anything
// above 32 MB), comes from the heap with the setting: no byte is then held in
// mappings (mallinfo2().hblkhd), before or after it is freed.
TEST(FreedMemoryKept, BigBlocksComeFromTheHeapOnGlibc) {
  ASSERT_TRUE(microcomp::keep_freed_memory_for_reuse());
  constexpr std::size_t kBytes = std::size_t(64) << 20;
  char* block = static_cast<char*>(std::malloc(kBytes));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBytes);
  EXPECT_EQ(mallinfo2().hblkhd, 0u);
  std::free(block);
  EXPECT_EQ(mallinfo2().hblkhd, 0u);
}

// A worker thread started after share_one_heap_between_threads() allocates from
// the main heap too: its 64 MB block is not a mapping of its own, as it would
// be from a thread arena (whose heaps hold at most 64 MB) whatever M_MMAP_MAX.
TEST(FreedMemoryKept, ThreadsSharingTheHeapGetBigBlocksFromItOnGlibc) {
  ASSERT_TRUE(microcomp::keep_freed_memory_for_reuse());
  ASSERT_TRUE(microcomp::share_one_heap_between_threads());
  std::size_t mapped_in_thread = 1;
  std::thread worker([&mapped_in_thread] {
    constexpr std::size_t kBytes = std::size_t(64) << 20;
    char* block = static_cast<char*>(std::malloc(kBytes));
    if (block == nullptr) return;
    std::memset(block, 1, kBytes);
    mapped_in_thread = mallinfo2().hblkhd;
    std::free(block);
  });
  worker.join();
  EXPECT_EQ(mapped_in_thread, 0u);
}
#endif
