// The peak RSS probe: a touched 256 MB buffer raises the high-water mark, and after it is freed a
// reset lowers the mark again (what lets `mvr bench` give each mode its own peak).
#include "bench/PeakRss.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

using namespace mvr;

TEST(PeakRss, ABufferRaisesTheMarkAndAResetAfterFreeingItLowersIt) {
    const std::int64_t before = bench::peakRssBytes();
    ASSERT_GT(before, 0) << "no VmHWM in /proc/self/status";
    ASSERT_TRUE(bench::resetPeakRss()) << "/proc/self/clear_refs cannot be written on this machine";
    const std::size_t n = std::size_t(256) << 20;
    char* p = static_cast<char*>(std::malloc(n));
    ASSERT_NE(p, nullptr);
    std::memset(p, 1, n);
    volatile char sink = p[n / 2];
    (void)sink;
    const std::int64_t withBuffer = bench::peakRssBytes();
    EXPECT_GE(withBuffer, std::int64_t(n));
    std::free(p); // above malloc's mmap threshold: returned to the system at once
    ASSERT_TRUE(bench::resetPeakRss());
    const std::int64_t after = bench::peakRssBytes();
    EXPECT_LT(after, withBuffer - (std::int64_t(200) << 20)) << "the reset did not lower the mark";
}
