#pragma once
// The samples that need neither their data nor a search, resolved straight into the position
// cache: from a ray's resolved prefix on, the run of samples that lie either in an air cell (all
// eight corners masked) or in a tight cell without a masked corner (TightCellMap). Their
// positions are exactly what the collector + resolver path gives them (kAirPosition, and
// interpolateOwn), but they skip that path's per-row buffers (points, weights, classes) and its
// copies: on a masked volume most samples are one of the two kinds.
#include "core/Embedding.h"
#include "core/Volume.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/Footprint.h"
#include "pipeline/RayPlan.h"

#include <glm/vec2.hpp>

#include <cstdint>
#include <vector>

namespace mvr::pipeline {

class TightCellMap;

class DirectSpan {
public:
    // airCells: one bit per dual cell whose corners are all masked (null: no air runs); tight:
    // null for none; own: the embedding (its normalised positions per voxel). All must outlive this object.
    // airBricks: null or empty for none (then air runs go sample by sample).
    DirectSpan(VolumeSize size, const std::vector<std::uint64_t>* airCells,
               const CpuSampleCollector::AirBricks* airBricks, const TightCellMap* tight, const Embedding& own);

    bool active() const { return air_ || tight_; }

    struct Run {
        std::int32_t count = 0, air = 0, tight = 0;
    };
    // Samples begin, begin+1, … of `ray` while each is air or tight-unmasked, positions into
    // out[0 …]; stops at the first other sample, at the end of the ray, or once `maxTight` tight
    // samples are written (air costs nothing to composite, tight samples count for the wave).
    Run resolve(const PlannedRay& ray, std::int32_t begin, double step, std::int32_t maxTight, glm::vec2* out) const;

private:
    bool airCell(std::int64_t cell) const { return air_ && (((*air_)[std::size_t(cell >> 6)] >> (cell & 63)) & 1u); }
    // After an air sample at ray parameter t in `cell`: the first sample index ≥ i + 1 that may lie
    // outside the cell's brick when that brick is all air, else i + 1.
    std::int32_t pastAirBrick(const PlannedRay& ray, std::int32_t i, double step, std::int64_t cell) const;

    VolumeSize size_;
    const std::vector<std::uint64_t>* air_;
    const CpuSampleCollector::AirBricks* bricks_;
    const TightCellMap* tight_;
    const Embedding& own_;
};

} // namespace mvr::pipeline
