// Regions of interest and reduction factors (core/VolumeRegion.h): each result voxel against the
// source voxel computed by hand, the embedding's normalised positions kept, errors that name the field.
#include "core/Error.h"
#include "core/Scene.h"
#include "core/VolumeRegion.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <numeric>

namespace mvr {
namespace {

// A W×H×Z volume whose value k of voxel (x, y, z) encodes its coordinates: 1000·x + 100·y + 10·z + k.
Volume codedVolume(VolumeSize s, int dims) {
    std::vector<float> v;
    for (int z = 0; z < s.z; ++z)
        for (int y = 0; y < s.y; ++y)
            for (int x = 0; x < s.x; ++x)
                for (int k = 0; k < dims; ++k) v.push_back(float(1000 * x + 100 * y + 10 * z + k));
    return Volume(s, dims, std::move(v), "coded");
}

TEST(VolumeRegion, RoiKeepsExactlyTheBoxInVoxelOrder) {
    const Volume v = codedVolume({7, 5, 4}, 2);
    VolumeRegion r;
    r.min = {2, 1, 1};
    r.max = {6, -1, 3};
    const Volume out = extractRegion(v, r);
    ASSERT_EQ(out.size(), (VolumeSize{4, 4, 2}));
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x)
                for (int k = 0; k < 2; ++k)
                    EXPECT_EQ(out.at(x, y, z, k), float(1000 * (x + 2) + 100 * (y + 1) + 10 * (z + 1) + k));
    EXPECT_EQ(out.origin(), glm::dvec3(2, 1, 1));
    EXPECT_EQ(out.spacing(), glm::dvec3(1.0));
}

TEST(VolumeRegion, DownsampleKeepsTheVoxelNearestEachBlocksCentre) {
    // f = 3 on 7 voxels: blocks [0,3) [3,6) [6,7) keep 1, 4, 6; on 5 voxels: [0,3) [3,5) keep 1, 3.
    const Volume v = codedVolume({7, 5, 3}, 1);
    VolumeRegion r;
    r.downsample = 3;
    const Volume out = extractRegion(v, r);
    ASSERT_EQ(out.size(), (VolumeSize{3, 2, 1}));
    const int xs[] = {1, 4, 6}, ys[] = {1, 3};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) EXPECT_EQ(out.at(x, y, 0, 0), float(1000 * xs[x] + 100 * ys[y] + 10 * 1));
    EXPECT_EQ(out.spacing(), glm::dvec3(3.0));
    EXPECT_EQ(out.origin(), glm::dvec3(1, 1, 1));
}

TEST(VolumeRegion, MaskAndEmbeddingFollowTheRegionAndTheTfKeepsItsMeaning) {
    Volume v = codedVolume({6, 6, 6}, 1);
    std::vector<std::uint8_t> mask(216, 0);
    for (std::size_t i = 0; i < mask.size(); i += 5) mask[i] = 1;
    v.setMask(mask);
    std::vector<float> xy(2 * 216);
    for (std::size_t i = 0; i < 216; ++i) {
        xy[2 * i] = float(i) * 0.5f - 7.f;
        xy[2 * i + 1] = float((i * 37) % 216);
    }
    const Embedding e(xy, "e");
    VolumeRegion r;
    r.min = {1, 2, 0};
    r.max = {5, 6, 4};
    r.downsample = 2;
    const Volume out = extractRegion(v, r);
    const Embedding eo = extractRegion(e, v.size(), r, "e");
    const std::vector<std::int64_t> src = r.sourceVoxels(v.size(), "test");
    ASSERT_EQ(std::int64_t(src.size()), out.voxelCount());
    ASSERT_EQ(eo.size(), out.voxelCount());
    for (std::int64_t i = 0; i < out.voxelCount(); ++i) {
        // Source by hand: blocks of 2 starting at min keep their first voxel.
        const int x = int(i % 2), y = int(i / 2 % 2), z = int(i / 4);
        const std::int64_t s = (1 + 2 * x) + 6 * ((2 + 2 * y) + 6 * (2 * z));
        EXPECT_EQ(src[std::size_t(i)], s);
        EXPECT_EQ(out.masked(i), v.masked(s)) << i;
        EXPECT_EQ(eo.at(i), e.at(s));
        EXPECT_EQ(eo.normalized(i), e.normalized(s)) << "the region's points keep the whole embedding's frame";
    }
}

TEST(VolumeRegion, BadRegionsNameTheField) {
    const Volume v = codedVolume({4, 4, 4}, 1);
    auto fieldOf = [&](VolumeRegion r) {
        try {
            (void)extractRegion(v, r);
        } catch (const InputError& e) {
            return e.field();
        }
        return std::string("none");
    };
    VolumeRegion r;
    r.min = {4, 0, 0};
    EXPECT_EQ(fieldOf(r), "volume.region.min");
    r = {};
    r.min = {2, 0, 0};
    r.max = {2, -1, -1};
    EXPECT_EQ(fieldOf(r), "volume.region.max");
    r.max = {5, -1, -1};
    EXPECT_EQ(fieldOf(r), "volume.region.max");
    r = {};
    r.downsample = 0;
    EXPECT_EQ(fieldOf(r), "volume.region.downsample");
    r.downsample = VolumeRegion::kMaxDownsample + 1;
    EXPECT_EQ(fieldOf(r), "volume.region.downsample");
}

TEST(VolumeRegion, RoiText) {
    const VolumeRegion r = parseRoiText("2:6,:,1:", "cli");
    EXPECT_EQ(r.min, glm::ivec3(2, 0, 1));
    EXPECT_EQ(r.max, glm::ivec3(6, -1, -1));
    EXPECT_EQ(roiText(r), "2:6,0:,1:");
    EXPECT_EQ(parseRoiText(roiText(r), "cli"), r);
    for (const char* bad : {"", "1:2", "1:2,3:4", "1:2,3:4,5:6,7:8", "a:2,0:1,0:1", "-1:2,0:1,0:1", "1-2,0:1,0:1"}) {
        try {
            (void)parseRoiText(bad, "cli");
            ADD_FAILURE() << "accepted \"" << bad << "\"";
        } catch (const InputError& e) {
            EXPECT_EQ(e.field(), "--roi") << bad;
        }
    }
}

TEST(VolumeRegion, SceneJsonRoundTripAndStrictKeys) {
    const nlohmann::json j = nlohmann::json::parse(R"({"mvr_scene": 1,
        "volume": {"file": "v.nrrd", "region": {"min": [1, 2, 3], "max": [10, -1, 9], "downsample": 2}},
        "embedding": {"file": "e.npy"}})");
    const Scene s = sceneFromJson(j, "s.json");
    EXPECT_EQ(s.region.min, glm::ivec3(1, 2, 3));
    EXPECT_EQ(s.region.max, glm::ivec3(10, -1, 9));
    EXPECT_EQ(s.region.downsample, 2);
    const Scene back = sceneFromJson(sceneToJson(s), "back");
    EXPECT_TRUE(back.sameDescription(s));
    EXPECT_FALSE(sceneToJson(Scene{}).contains("region")) << "the whole volume writes no region";
    for (const char* bad : {R"({"min": [1.5, 0, 0]})", R"({"downsample": 0})", R"({"size": [1, 2, 3]})"}) {
        nlohmann::json b = j;
        b["volume"]["region"] = nlohmann::json::parse(bad);
        EXPECT_THROW(sceneFromJson(b, "s.json"), InputError) << bad;
    }
}

} // namespace
} // namespace mvr
