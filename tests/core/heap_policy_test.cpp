// core::retainFreedMemory (core/heap_policy.h): large blocks come from the heap and stay there
// once freed, so that the smoother's batch steps do not map fresh pages every time.

#include "ocslam/core/heap_policy.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ocslam {
namespace {

TEST(HeapPolicy, LargeBlocksAreNotMappedAndStayInTheHeapOnceFreed) {
#if defined(__GLIBC__)
  core::retainFreedMemory();
  const std::size_t size = 8u << 20;  // far above glibc's default 128 KiB mmap threshold
  const struct mallinfo2 before = mallinfo2();
  void* p = std::malloc(size);
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, size);
  const struct mallinfo2 during = mallinfo2();
  EXPECT_EQ(during.hblks, before.hblks) << "the block was mapped, not taken from the heap";
  std::free(p);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_GE(after.fordblks, size) << "the freed block was given back to the kernel";
#else
  GTEST_SKIP() << "the heap policy applies to glibc only";
#endif
}

}  // namespace
}  // namespace ocslam
