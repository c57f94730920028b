// The hover read-out (render/VoxelPick.h) on the phantom against an independent computation: the
// pixel's ray sampled every 0.002 voxels (no DDA, no slab test), the first sample inside the clip
// box whose voxel is drawn; its region from the phantom's own labels (the TF region of a phantom
// structure has the structure's name); its top channels ranked from a scan of the volume.
#include "common/DenseRayHit.h"
#include "render/VoxelPick.h"

#include "core/Phantom.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace mvr {
namespace {

struct PhantomCase {
    Phantom ph;
    Scene scene;
};

PhantomCase phantom32() {
    PhantomParams p;
    p.size = 32;
    p.dims = 6;
    p.seed = 3;
    PhantomCase c{makePhantom(p), {}};
    c.scene.volume = std::make_shared<Volume>(c.ph.volume);
    c.scene.embedding = std::make_shared<Embedding>(c.ph.embedding);
    c.scene.tf = c.ph.tf;
    c.scene.camera = phantomCamera(32);
    return c;
}

constexpr int kW = 64, kH = 48;

// Every 4th pixel of a 64×48 view: the pick equals the dense sampling's voxel, hit or miss.
void expectPicksMatchSampling(const Scene& s, const char* what) {
    const bool mip = s.settings.mode == RenderMode::MIP;
    int hits = 0, misses = 0;
    for (int py = 1; py < kH; py += 4)
        for (int px = 1; px < kW; px += 4) {
            const std::optional<glm::ivec3> want = test::denseRayHit(s, s.camera->pixelRay(px, py, kW, kH), mip);
            const std::optional<VoxelPick> got = pickVoxel(s, *s.camera, kW, kH, px, py);
            ASSERT_EQ(got.has_value(), want.has_value()) << what << " pixel " << px << "," << py;
            if (!want) {
                ++misses;
                continue;
            }
            ++hits;
            EXPECT_EQ(got->voxel, *want) << what << " pixel " << px << "," << py;
        }
    // The view shows the phantom and background around it: both kinds were checked.
    EXPECT_GT(hits, 20) << what;
    EXPECT_GT(misses, 5) << what;
}

TEST(VoxelPick, FirstDrawnVoxelAlongThePixelRay) {
    PhantomCase c = phantom32();
    expectPicksMatchSampling(c.scene, "embedded");
    c.scene.settings.clipMin = {0.4, 0.0, 0.3};
    c.scene.settings.clipMax = {1.0, 0.8, 1.0};
    expectPicksMatchSampling(c.scene, "clipped");
    c.scene.settings = RenderSettings{};
    c.scene.settings.mode = RenderMode::MIP;
    expectPicksMatchSampling(c.scene, "mip");
}

TEST(VoxelPick, ClippedVoxelsAreNeverPicked) {
    PhantomCase c = phantom32();
    c.scene.settings.clipMin = {0.5, 0.0, 0.0};
    int hits = 0;
    for (int py = 0; py < kH; py += 3)
        for (int px = 0; px < kW; px += 3)
            if (auto p = pickVoxel(c.scene, *c.scene.camera, kW, kH, px, py)) {
                ++hits;
                EXPECT_GE(p->voxel.x, 16) << px << "," << py;
            }
    EXPECT_GT(hits, 10);
}

TEST(VoxelPick, CentrePixelNamesTheStructureItHits) {
    PhantomCase c = phantom32();
    const Scene& s = c.scene;
    const auto pick = pickVoxel(s, *s.camera, kW, kH, kW / 2, kH / 2);
    ASSERT_TRUE(pick.has_value());
    const std::int64_t i = s.volume->index(pick->voxel.x, pick->voxel.y, pick->voxel.z);
    const auto label = PhantomLabel(c.ph.labels[std::size_t(i)]);
    // The ray from the camera towards the centre enters the phantom through its outer shell.
    EXPECT_EQ(label, PhantomLabel::OuterShell) << pickText(*pick);
    EXPECT_EQ(pick->regionName, std::string(phantomLabelName(label))) << pickText(*pick);
    ASSERT_GE(pick->region, 0);
    EXPECT_EQ(s.tf.region(pick->region).name, pick->regionName);
    // Over the whole view: the region named is the hit voxel's structure for nearly every pixel
    // (a voxel's embedding point can fall outside its cluster's ±3σ rectangle, or into another's).
    int same = 0, hits = 0;
    for (int py = 0; py < kH; py += 2)
        for (int px = 0; px < kW; px += 2)
            if (auto p = pickVoxel(s, *s.camera, kW, kH, px, py)) {
                ++hits;
                const std::int64_t j = s.volume->index(p->voxel.x, p->voxel.y, p->voxel.z);
                same += int(p->regionName == phantomLabelName(PhantomLabel(c.ph.labels[std::size_t(j)])));
            }
    ASSERT_GT(hits, 100);
    EXPECT_GE(same, hits * 95 / 100) << same << " of " << hits;
}

TEST(VoxelPick, TopChannelsAreRankedWithinTheUnmaskedRange) {
    PhantomCase c = phantom32();
    const Scene& s = c.scene;
    const Volume& v = *s.volume;
    // Ranges over the unmasked voxels, scanned here.
    std::vector<float> lo(std::size_t(v.dims()), INFINITY), hi(std::size_t(v.dims()), -INFINITY);
    for (std::int64_t i = 0; i < v.voxelCount(); ++i) {
        if (v.masked(i)) continue;
        for (int k = 0; k < v.dims(); ++k) {
            lo[std::size_t(k)] = std::min(lo[std::size_t(k)], v.voxel(i)[k]);
            hi[std::size_t(k)] = std::max(hi[std::size_t(k)], v.voxel(i)[k]);
        }
    }
    int checked = 0;
    for (int py = 2; py < kH; py += 7)
        for (int px = 2; px < kW; px += 7) {
            const auto pick = pickVoxel(s, *s.camera, kW, kH, px, py);
            if (!pick) continue;
            ++checked;
            std::vector<std::pair<double, int>> rank;
            for (int k = 0; k < v.dims(); ++k)
                rank.push_back({-(v.at(pick->voxel.x, pick->voxel.y, pick->voxel.z, k) - lo[std::size_t(k)]) /
                                    (hi[std::size_t(k)] - lo[std::size_t(k)]),
                                k});
            std::sort(rank.begin(), rank.end());
            ASSERT_EQ(pick->top.size(), 3u);
            for (std::size_t t = 0; t < 3; ++t) {
                EXPECT_EQ(pick->top[t].dim, rank[t].second) << px << "," << py << " #" << t;
                EXPECT_EQ(pick->top[t].name, v.dimensionName(rank[t].second));
                EXPECT_NEAR(pick->top[t].rank, -rank[t].first, 1e-6);
                EXPECT_EQ(pick->top[t].value, v.at(pick->voxel.x, pick->voxel.y, pick->voxel.z, rank[t].second));
            }
            const std::string text = pickText(*pick);
            EXPECT_NE(text.find(pick->top[0].name), std::string::npos) << text;
            EXPECT_NE(text.find(pick->regionName), std::string::npos) << text;
        }
    EXPECT_GT(checked, 5);
}

TEST(VoxelPick, NothingWithoutDataOrOutsideTheView) {
    PhantomCase c = phantom32();
    EXPECT_FALSE(pickVoxel(c.scene, *c.scene.camera, kW, kH, -1, 3).has_value());
    EXPECT_FALSE(pickVoxel(c.scene, *c.scene.camera, kW, kH, kW, 3).has_value());
    Scene empty;
    EXPECT_FALSE(pickVoxel(empty, Camera{}, kW, kH, 3, 3).has_value());
    // A corner pixel looks past the phantom.
    EXPECT_FALSE(pickVoxel(c.scene, *c.scene.camera, kW, kH, 0, 0).has_value());
}

} // namespace
} // namespace mvr
