// RayPlanner: planned counts come from core/RayGeometry (docs/decisions.md D3), misses cost
// nothing, the order is progressive, batches respect the budget and cover every ray once.
#include "PipelineTestUtil.h"

#include "core/RayGeometry.h"
#include "pipeline/RayPlanner.h"

#include <set>

using namespace mvr;
using namespace mvr::pipeline;
using namespace mvr::pipeline::test;

TEST(RayPlanner, CountsMatchRayGeometryAndMissesArePruned) {
    const VolumeSize size{16, 12, 10};
    ViewSpec v;
    v.camera.target = glm::dvec3(8, 6, 5);
    v.camera.eye = glm::dvec3(30, 20, 40);
    v.width = 40;
    v.height = 30;
    v.step = 0.37;
    v.clipMin = {0.1, 0.0, 0.2};
    v.clipMax = {0.9, 1.0, 0.8};
    v.volumeSize = size;
    const RayPlan plan = RayPlanner::plan(v);
    const ClipBox box = clipBoxVoxels(glm::dvec3(16, 12, 10), v.clipMin, v.clipMax);
    std::set<int> seen;
    std::int64_t hits = 0, total = 0;
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) {
            const Ray r = v.camera.pixelRay(x, y, v.width, v.height);
            if (sampleCount(intersectBox(r.origin, r.direction, box.lo, box.hi), v.step) > 0) ++hits;
        }
    for (const PlannedRay& r : plan.rays) {
        EXPECT_TRUE(seen.insert(r.pixel).second) << "pixel planned twice";
        const Ray pr = v.camera.pixelRay(r.pixel % v.width, r.pixel / v.width, v.width, v.height);
        const RaySpan span = intersectBox(pr.origin, pr.direction, box.lo, box.hi);
        ASSERT_TRUE(span.hit);
        EXPECT_EQ(r.samples, sampleCount(span, v.step));
        EXPECT_EQ(r.firstSample, total);
        // The last sample lies inside the span, one more would not.
        EXPECT_LT(r.sampleT(r.samples - 1, v.step), r.tExit);
        EXPECT_GE(r.sampleT(r.samples, v.step), r.tExit - 1e-12);
        total += r.samples;
    }
    EXPECT_EQ(std::int64_t(plan.rays.size()), hits);
    EXPECT_GT(hits, 0);
    EXPECT_LT(hits, std::int64_t(v.width) * v.height); // some rays miss and are not planned
    EXPECT_EQ(plan.totalSamples, total);
}

TEST(RayPlanner, ProgressiveOrderCoversTheScreenEarly) {
    // The first 1/64 of a full-screen plan holds one pixel of every 8×8 tile.
    ViewSpec v;
    v.camera.target = glm::dvec3(8);
    v.camera.eye = glm::dvec3(8, 8, 9); // inside the volume: every ray hits
    v.width = 64;
    v.height = 48;
    v.volumeSize = {16, 16, 16};
    const RayPlan plan = RayPlanner::plan(v);
    ASSERT_EQ(plan.rays.size(), std::size_t(64 * 48));
    std::set<int> tiles;
    for (std::size_t i = 0; i < plan.rays.size() / 64; ++i) {
        const int px = plan.rays[i].pixel % v.width, py = plan.rays[i].pixel / v.width;
        tiles.insert((py / 8) * 8 + px / 8);
    }
    EXPECT_EQ(tiles.size(), std::size_t(8 * 6));
    std::set<int> ranks;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) ranks.insert(RayPlanner::ditherRank(x, y));
    EXPECT_EQ(ranks.size(), 64u);
}

TEST(RayPlanner, BatchesRespectTheBudgetAndCoverEveryRayOnce) {
    const SmallScene s = smallPhantom(16, 4);
    const RayPlan plan = RayPlanner::plan(viewOf(*s.volume, 32, 32));
    ASSERT_FALSE(plan.empty());
    for (std::int32_t wave : {0, 8}) {
        BatchLimits l;
        l.bytesPerSample = 100;
        l.memoryBudgetBytes = 100 * 500; // 500 in-flight samples
        l.waveLength = wave;
        const auto batches = RayPlanner::batches(plan, l);
        std::size_t next = 0;
        for (const RayBatch& b : batches) {
            EXPECT_EQ(b.rayBegin, next);
            EXPECT_GT(b.rayEnd, b.rayBegin);
            next = b.rayEnd;
            std::int64_t inflight = 0, samples = 0;
            for (std::size_t r = b.rayBegin; r < b.rayEnd; ++r) {
                inflight += std::min<std::int64_t>(plan.rays[r].samples, b.waveLength);
                samples += plan.rays[r].samples;
            }
            EXPECT_EQ(samples, b.samples);
            EXPECT_LE(inflight * l.bytesPerSample, l.memoryBudgetBytes);
            if (wave > 0) {
                EXPECT_LE(b.waveLength, wave);
            }
        }
        EXPECT_EQ(next, plan.rays.size());
        EXPECT_GT(batches.size(), 3u);
    }
    // A single ray larger than the budget is split into short waves, never dropped.
    BatchLimits tiny;
    tiny.bytesPerSample = 100;
    tiny.memoryBudgetBytes = 100 * 3;
    const auto batches = RayPlanner::batches(plan, tiny);
    EXPECT_EQ(batches.size(), plan.rays.size());
    for (const RayBatch& b : batches) EXPECT_LE(b.waveLength, 3);
}

TEST(RayPlanner, EmptyViewPlansNothingAndHasNoBatches) {
    // docs/decisions.md D10: in the reference plugin an empty view left an empty batch list that
    // was indexed anyway.
    ViewSpec v;
    v.camera.target = glm::dvec3(-100, 0, 0);
    v.camera.eye = glm::dvec3(-90, 0, 0); // looking away from the volume
    v.width = 16;
    v.height = 16;
    v.volumeSize = {8, 8, 8};
    const RayPlan plan = RayPlanner::plan(v);
    EXPECT_TRUE(plan.empty());
    EXPECT_EQ(plan.totalSamples, 0);
    EXPECT_TRUE(RayPlanner::batches(plan, BatchLimits{}).empty());
}
