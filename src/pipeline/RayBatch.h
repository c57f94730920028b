#pragma once
// A contiguous range of a RayPlan's rays processed together: its samples are collected, searched
// and estimated as a unit, and its result is what one progressive step adds to the image.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mvr::pipeline {

struct RayBatch {
    std::size_t rayBegin = 0, rayEnd = 0; // [rayBegin, rayEnd) in RayPlan::rays
    std::int64_t samples = 0;             // planned samples of those rays
    std::int64_t firstSample = 0;         // RayPlan::rays[rayBegin].firstSample
    // Largest number of samples of one ray processed in one wave (front-to-back slices); the
    // collection buffers of a wave never exceed the memory budget.
    std::int32_t waveLength = 0;
    std::size_t rays() const { return rayEnd - rayBegin; }
};

// Bytes one in-flight sample costs while its batch is processed: the collected D-vector and its
// mask weight, k neighbour labels and distances, the estimated position and bookkeeping.
std::int64_t bytesPerInFlightSample(int dims, int k);

} // namespace mvr::pipeline
