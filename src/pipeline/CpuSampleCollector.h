#pragma once
// The CPU path of sample collection (see SampleCollector for the interpolation rule). Positions
// are evaluated in double from the planned ray; accumulation is in double, results are float.
#include "core/Volume.h"
#include "pipeline/SampleCollector.h"

#include <cstdint>
#include <vector>

namespace mvr::pipeline {

class CpuSampleCollector final : public SampleCollector {
public:
    // `volume` must outlive the collector. threads 0 = all cores.
    explicit CpuSampleCollector(const Volume& volume, int threads = 0);
    std::string name() const override { return "cpu"; }
    // Whether air samples (o < ½) get their values (only needed when they are searched anyway,
    // skipMasked off); without, they cost only the mask lookups and their values are left
    // unwritten (nobody reads them).
    void setAirValues(bool on) { airValues_ = on; }
    // Samples in a tight cell of `map` (null: none) get their weight but no values: the resolver
    // interpolates their positions from the corners and never reads their data.
    void setSkipValuesIn(const class TightCellMap* map) { tight_ = map; }
    void collect(const RayPlan& plan, std::span<const SampleSegment> segments, float* values, float* weights,
                 glm::dvec3* points = nullptr) override;

    // One bit per dual cell whose eight corners are all masked (empty for a volume without a
    // mask): DirectSpan writes such samples as air without collecting them.
    const std::vector<std::uint64_t>& airCells() const { return airCells_; }
    // Blocks of kSize³ dual cells that are all air cells, so a ray crosses them without looking
    // at their samples one by one (empty without a mask).
    struct AirBricks {
        static constexpr int kSize = 8;
        int nx = 0, ny = 0, nz = 0;
        std::vector<std::uint8_t> allAir; // one byte per brick, bx + nx·(by + ny·bz)
        bool empty() const { return allAir.empty(); }
        std::size_t index(int bx, int by, int bz) const {
            return std::size_t(bx + std::int64_t(nx) * (by + std::int64_t(ny) * bz));
        }
    };
    const AirBricks& airBricks() const { return airBricks_; }

    // One sample at voxel-space position p (values: dims floats). Returns the weight o.
    static float sampleAt(const Volume& volume, const glm::dvec3& p, float* values, bool airValues = true);

private:
    bool airCell(std::int64_t cell) const {
        return !airCells_.empty() && ((airCells_[std::size_t(cell >> 6)] >> (cell & 63)) & 1u);
    }

    const Volume& volume_;
    int threads_;
    bool airValues_ = true;
    // One bit per dual cell whose eight corners are all masked: its samples are air for the
    // price of one lookup (most of a masked volume's bounding box is such cells).
    std::vector<std::uint64_t> airCells_;
    AirBricks airBricks_;
    const TightCellMap* tight_ = nullptr;
};

} // namespace mvr::pipeline
