#pragma once
// How a sample's position was obtained — counted per run, and the unit of the benchmark's
// "skip what a scene does not need" strategies.
#include <cstdint>

namespace mvr::pipeline {

enum class SampleClass : std::uint8_t {
    Air,      // interpolated mask weight < ½ (or no neighbour found): never coloured
    Tight,    // all corners in one tight cluster: interpolated corner positions, no search
    Corner,   // nearest corner voxel within the data threshold: estimated from the corners, no search
    Searched, // batched neighbour search
};

struct ResolveCounts {
    std::int64_t air = 0, airSearched = 0, tight = 0, corner = 0, searched = 0;
    std::int64_t byCell = 0; // of `searched`: exact searches shared per cell (ann::MixtureSearch)
    std::int64_t inSubBox = 0; // of `byCell`: scanning only the points restricted to a box smaller than the cell
    std::int64_t refined = 0; // of `searched`: searched a second time (FullDataParams::refineSpread)
    std::int64_t total() const { return air + tight + corner + searched; }
    std::int64_t queries() const { return searched + airSearched; }
    ResolveCounts& operator+=(const ResolveCounts& o) {
        air += o.air;
        airSearched += o.airSearched;
        tight += o.tight;
        corner += o.corner;
        searched += o.searched;
        byCell += o.byCell;
        inSubBox += o.inSubBox;
        refined += o.refined;
        return *this;
    }
};

} // namespace mvr::pipeline
