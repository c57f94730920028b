#pragma once
// The GPU path of pipeline::SampleCollector: shaders/modes/full_collect.comp over the
// FullDataAtlas. One dispatch per chunk of rows whose output fits one SSBO binding
// (GlLimits::maxShaderStorageBlockSize, 128 MiB on llvmpipe); work groups are split over x and y
// to stay within GL_MAX_COMPUTE_WORK_GROUP_COUNT. Needs the GL context current when called.
#include "pipeline/SampleCollector.h"
#include "render/FullDataAtlas.h"
#include "render/gl/Buffer.h"
#include "render/gl/GlLimits.h"
#include "render/gl/Program.h"

#include <glm/vec2.hpp>

#include <cstdint>

namespace mvr {

class FullDataGpuCollector final : public pipeline::SampleCollector {
public:
    // The atlas must be up to date for the volume the pipeline samples and outlive the collector.
    FullDataGpuCollector(const FullDataAtlas& atlas, const gl::GlLimits& limits);
    std::string name() const override { return "gpu"; }
    void collect(const pipeline::RayPlan& plan, std::span<const pipeline::SampleSegment> segments, float* values,
                 float* weights, glm::dvec3* points = nullptr) override;
    // Rows per dispatch (bounded by the SSBO limit; tests lower it to force several dispatches).
    void setMaxRowsPerDispatch(std::int64_t rows) { maxRows_ = rows; }
    std::int64_t dispatches() const { return dispatches_; }

private:
    const FullDataAtlas& atlas_;
    gl::GlLimits limits_;
    gl::Program program_;
    std::int64_t maxRows_ = 0;
    std::int64_t dispatches_ = 0;
};

// Work groups of `groupSize` invocations for `items` items, split as (x, y) so that both stay
// within the limits; x·y·groupSize ≥ items. Throws gl::GlError if impossible.
glm::uvec2 computeGrid(std::int64_t items, int groupSize, const gl::GlLimits& limits);

} // namespace mvr
