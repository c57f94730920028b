// DirectSpan resolves air and tight-unmasked samples in place: it must give exactly what a
// sample-by-sample walk gives (cell lookups, interpolateOwn), with and without the air bricks that
// let it cross all-air blocks without looking at their samples.
#include "PipelineTestUtil.h"

#include "core/Random.h"
#include "pipeline/DirectSpan.h"
#include "pipeline/TightCellMap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mvr::pipeline::test {
namespace {

// A ray through the volume box [0, n]³ from a random point in direction `dir` (unit), planned like
// the planner does (slab test, samples at tEnter + i·step).
PlannedRay rayThrough(const VolumeSize& s, glm::dvec3 origin, glm::dvec3 dir, double step) {
    dir = glm::normalize(dir);
    double t0 = -1e30, t1 = 1e30;
    const double hi[3] = {double(s.x), double(s.y), double(s.z)};
    for (int a = 0; a < 3; ++a) {
        if (dir[a] == 0.0) continue;
        double ta = (0.0 - origin[a]) / dir[a], tb = (hi[a] - origin[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    PlannedRay r;
    r.origin = origin;
    r.dir = dir;
    r.tEnter = std::max(t0, 0.0);
    r.tExit = t1;
    r.samples = std::max(1, int(std::ceil((r.tExit - r.tEnter) / step)));
    return r;
}

} // namespace

TEST(DirectSpan, ResolvesAirAndTightSamplesExactlyAsOneByOne) {
    const SmallScene s = smallPhantom(40, 3); // a sphere in a box: the corners are all-air bricks
    const Volume& vol = *s.volume;
    const VolumeSize size = vol.size();
    CpuSampleCollector collector(vol, 2);
    ASSERT_FALSE(collector.airCells().empty());
    std::int64_t airBricks = 0;
    for (std::uint8_t b : collector.airBricks().allAir) airBricks += b;
    ASSERT_GT(airBricks, 0);
    const TightCellMap tight(vol, *s.embedding, 0.6, 0.2, 2);
    // The oracle interpolates the stored copy of the normalised positions; DirectSpan computes
    // them from the embedding.
    const std::vector<float> own = s.embedding->normalizedAll();
    auto ownOracle = [&](const Footprint& fp) {
        double ax = 0.0, ay = 0.0, o = 0.0;
        for (int c = 0; c < 8; ++c) {
            if (vol.masked(fp.voxel[c])) continue;
            const double w = fp.weight[c];
            o += w;
            ax += w * double(own[std::size_t(2 * fp.voxel[c])]);
            ay += w * double(own[std::size_t(2 * fp.voxel[c] + 1)]);
        }
        return glm::vec2(float(ax / o), float(ay / o));
    };
    const DirectSpan withBricks(size, &collector.airCells(), &collector.airBricks(), &tight, *s.embedding);
    const DirectSpan perSample(size, &collector.airCells(), nullptr, &tight, *s.embedding);

    auto airCell = [&](std::int64_t cell) {
        std::int64_t c[8];
        cellCorners(cell, size, c);
        for (int k = 0; k < 8; ++k)
            if (!vol.masked(c[k])) return false;
        return true;
    };
    Random rng(11);
    const double step = 0.5;
    std::int64_t air = 0, tightN = 0, rays = 0;
    for (int n = 0; n < 400; ++n) {
        // Axis-aligned, diagonal and random directions, both signs.
        glm::dvec3 dir(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        if (n % 5 == 0) dir = glm::dvec3(0, 0, n % 10 == 0 ? 1 : -1);
        if (n % 7 == 0) dir = glm::dvec3(1, -1, 1);
        const glm::dvec3 at(rng.uniform(0, 40), rng.uniform(0, 40), rng.uniform(0, 40));
        const PlannedRay r = rayThrough(size, at - 100.0 * glm::normalize(dir), dir, step);
        if (!(r.tExit > r.tEnter)) continue;
        ++rays;
        for (std::int32_t begin : {0, r.samples / 3, r.samples / 2}) {
            for (std::int32_t maxTight : {1000000, 3}) {
                std::vector<glm::vec2> a(std::size_t(r.samples), glm::vec2(-7.f)), b = a;
                const DirectSpan::Run ra = withBricks.resolve(r, begin, step, maxTight, a.data());
                const DirectSpan::Run rb = perSample.resolve(r, begin, step, maxTight, b.data());
                ASSERT_EQ(ra.count, rb.count);
                ASSERT_EQ(ra.air, rb.air);
                ASSERT_EQ(ra.tight, rb.tight);
                ASSERT_EQ(ra.count, ra.air + ra.tight);
                ASSERT_LE(ra.tight, maxTight);
                for (std::int32_t i = 0; i < ra.count; ++i) {
                    ASSERT_EQ(a[std::size_t(i)], b[std::size_t(i)]);
                    const glm::dvec3 p = r.samplePosition(begin + i, step);
                    const Footprint fp = footprint(p, size);
                    if (isAir(a[std::size_t(i)])) {
                        ASSERT_TRUE(airCell(fp.cell)) << "ray " << n << " sample " << begin + i;
                    } else {
                        ASSERT_TRUE(tight.tightUnmasked(fp.cell));
                        // (to rounding: the compiler may fuse the two sums differently)
                        const glm::vec2 want = ownOracle(fp);
                        ASSERT_NEAR(a[std::size_t(i)].x, want.x, 1e-6);
                        ASSERT_NEAR(a[std::size_t(i)].y, want.y, 1e-6);
                    }
                }
                // It stops at the ray's end, at the tight budget, or at a sample that is neither.
                const std::int32_t next = begin + ra.count;
                if (next < r.samples && ra.tight < maxTight) {
                    const std::int64_t cell = footprint(r.samplePosition(next, step), size).cell;
                    EXPECT_FALSE(airCell(cell));
                    EXPECT_FALSE(tight.tightUnmasked(cell));
                }
                if (maxTight > 1000) air += ra.air, tightN += ra.tight;
            }
        }
    }
    EXPECT_GT(rays, 300);
    EXPECT_GT(air, 1000);
    EXPECT_GT(tightN, 100);
}

} // namespace mvr::pipeline::test
