// The memory setting every program and test runs with (core/memory.hpp). Its
// header comes first here on purpose: the setting must hold whatever a file
// includes before it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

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
#endif
