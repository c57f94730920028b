#include "render/FullDataGpuCollector.h"

#include "render/FullDataBindings.h"
#include "render/ModePass.h"

#include "render/ShaderLibrary.h"
#include "render/gl/GlError.h"

#include <algorithm>
#include <vector>

namespace mvr {

glm::uvec2 computeGrid(std::int64_t items, int groupSize, const gl::GlLimits& limits) {
    const std::int64_t groups = (items + groupSize - 1) / groupSize;
    const std::int64_t maxX = std::max<std::int64_t>(1, limits.maxComputeWorkGroupCount[0]);
    const std::int64_t maxY = std::max<std::int64_t>(1, limits.maxComputeWorkGroupCount[1]);
    if (groups <= maxX) return {unsigned(std::max<std::int64_t>(groups, 1)), 1u};
    const std::int64_t y = (groups + maxX - 1) / maxX;
    if (y > maxY) throw gl::GlError("computeGrid: " + std::to_string(items) + " items exceed the work-group limits");
    return {unsigned(maxX), unsigned(y)};
}

namespace {
struct GpuSegment {
    float entry[4];
    float dir[4];
    std::int32_t info[4];
};
static_assert(sizeof(GpuSegment) == 48);
} // namespace

FullDataGpuCollector::FullDataGpuCollector(const FullDataAtlas& atlas, const gl::GlLimits& limits)
    : atlas_(atlas), limits_(limits) {
    program_ = gl::Program::compute("modes/full_collect.comp", ShaderLibrary::embedded().stage(
                                                                     GL_COMPUTE_SHADER, "modes/full_collect.comp"));
}

void FullDataGpuCollector::collect(const pipeline::RayPlan& plan, std::span<const pipeline::SampleSegment> segments,
                                   float* values, float* weights, glm::dvec3* points) {
    if (segments.empty()) return;
    const int d = atlas_.dims();
    const std::int64_t rowBytes = std::int64_t(d + 1) * 4;
    std::int64_t maxRows = std::max<std::int64_t>(1, limits_.maxShaderStorageBlockSize / rowBytes);
    if (maxRows_ > 0) maxRows = std::min(maxRows, maxRows_);
    const AtlasLayout& l = atlas_.layout();
    const VolumeSize vs = atlas_.volumeSize();
    program_.use();
    program_.setUniform("uVolumeSize", glm::vec3(float(vs.x), float(vs.y), float(vs.z)));
    program_.setUniform("uAtlasSize", glm::vec3(l.size));
    program_.setUniform("uBrickGrid", l.grid);
    program_.setUniform("uBricks", l.bricks);
    program_.setUniform("uDims", d);
    TextureBinder(program_).bind("uAtlas", atlas_.texture());

    struct Piece {
        std::int64_t outRow; // row in the caller's output
        std::int32_t count;
    };
    std::vector<GpuSegment> chunk;
    std::vector<Piece> pieces;
    std::int64_t chunkRows = 0;
    auto flush = [&]() {
        if (chunk.empty()) return;
        gl::Buffer segs = gl::Buffer::fromVector(chunk);
        gl::Buffer out(std::size_t(chunkRows * rowBytes));
        segs.bindBase(GL_SHADER_STORAGE_BUFFER, fullbind::kSegments);
        out.bindBase(GL_SHADER_STORAGE_BUFFER, fullbind::kOutput);
        program_.setUniform("uSegmentCount", unsigned(chunk.size()));
        program_.setUniform("uRowCount", unsigned(chunkRows));
        const glm::uvec2 grid = computeGrid(chunkRows, 64, limits_);
        glDispatchCompute(grid.x, grid.y, 1);
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        ++dispatches_;
        const std::vector<float> rows = out.download<float>();
        std::int64_t r = 0;
        for (const Piece& p : pieces) {
            for (std::int32_t i = 0; i < p.count; ++i, ++r) {
                const float* src = rows.data() + r * (d + 1);
                std::copy_n(src, d, values + (p.outRow + i) * d);
                weights[p.outRow + i] = src[d];
            }
        }
        chunk.clear();
        pieces.clear();
        chunkRows = 0;
    };
    const double step = plan.view.step;
    for (const pipeline::SampleSegment& s : segments) {
        const pipeline::PlannedRay& ray = plan.rays[s.ray];
        const glm::dvec3 entry = ray.origin + ray.tEnter * ray.dir;
        std::int32_t done = 0;
        while (done < s.count) {
            if (chunkRows >= maxRows) flush();
            const std::int32_t take = std::int32_t(std::min<std::int64_t>(s.count - done, maxRows - chunkRows));
            GpuSegment g{{float(entry.x), float(entry.y), float(entry.z), float(step)},
                         {float(ray.dir.x), float(ray.dir.y), float(ray.dir.z), 0.f},
                         {s.begin + done, take, std::int32_t(chunkRows), 0}};
            chunk.push_back(g);
            pieces.push_back({s.outOffset + done, take});
            chunkRows += take;
            done += take;
        }
    }
    flush();
    if (points) {
        // The CPU's double positions (the resolver's footprints are computed from them).
        for (const pipeline::SampleSegment& s : segments) {
            const pipeline::PlannedRay& ray = plan.rays[s.ray];
            for (std::int32_t i = 0; i < s.count; ++i)
                if (weights[s.outOffset + i] >= 0.5f) points[s.outOffset + i] = ray.samplePosition(s.begin + i, step);
        }
    }
}

} // namespace mvr
