#pragma once
// The process's peak resident set size (Linux): VmHWM of /proc/self/status, the high-water mark of
// the memory this process has in RAM (its heap, the volume, and — with a software GL such as
// llvmpipe — the textures, which live in the process). resetPeakRss() lowers the mark to the
// current RSS (writing "5" to /proc/self/clear_refs, Linux ≥ 4.0), so the peak read after some
// work is the peak during it. What it does not see: memory a GPU driver keeps on a graphics card,
// pages swapped out, and memory freed and re-used within the span (only the maximum is kept).
#include <cstdint>

namespace mvr::bench {

// True when the mark was reset (false where /proc/self/clear_refs cannot be written).
bool resetPeakRss();
// VmHWM in bytes, or −1 where /proc/self/status has none.
std::int64_t peakRssBytes();
// VmRSS in bytes (what the process has in RAM now), or −1 where /proc/self/status has none.
std::int64_t currentRssBytes();

} // namespace mvr::bench
