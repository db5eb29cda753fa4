#include "bench/pipeline/memory_high_water.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

namespace nicobench::pipeline {
namespace {

// Touching 64 MiB raises the mark by about that much; after the buffer is freed and the
// mark reset, the mark is back near the current RSS.
TEST(MemoryHighWaterTest, PeakFollowsAnAllocationAndResets) {
  const MemoryUsage before = ReadMemoryUsage();
  ASSERT_GT(before.current_bytes, 0);
  ASSERT_GE(before.peak_bytes, before.current_bytes);
  const bool resettable = ResetPeakMemory();
  const MemoryUsage start = ReadMemoryUsage();
  constexpr std::size_t kBytes = 64u << 20;
  {
    std::unique_ptr<char[]> block(new char[kBytes]);
    std::memset(block.get(), 1, kBytes);
    const MemoryUsage during = ReadMemoryUsage();
    EXPECT_GE(during.peak_bytes, start.current_bytes + static_cast<std::int64_t>(kBytes) * 9 / 10);
    EXPECT_EQ(block[kBytes - 1], 1);
  }
  if (!resettable) GTEST_SKIP() << "/proc/self/clear_refs refused: the mark cannot be reset";
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer keeps freed blocks in its quarantine, still resident.
  GTEST_SKIP() << "under AddressSanitizer a freed block stays resident (quarantine)";
#endif
  ASSERT_TRUE(ResetPeakMemory());
  const MemoryUsage after = ReadMemoryUsage();
  EXPECT_LT(after.peak_bytes, start.current_bytes + static_cast<std::int64_t>(kBytes) / 2);
}

}  // namespace
}  // namespace nicobench::pipeline
