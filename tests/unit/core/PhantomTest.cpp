#include "core/Phantom.h"
#include "core/Scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>
#include <utility>
#include <vector>

using namespace mvr;

TEST(Phantom, IsDeterministicAndSeedDependent) {
    PhantomParams p;
    p.size = 16;
    p.dims = 5;
    const Phantom a = makePhantom(p), b = makePhantom(p);
    EXPECT_EQ(a.volume.values(), b.volume.values());
    EXPECT_EQ(a.embedding.raw(), b.embedding.raw());
    p.seed = 2;
    EXPECT_NE(makePhantom(p).volume.values(), a.volume.values());
}

TEST(Phantom, HasEveryStructureAndMaskedBackground) {
    PhantomParams p;
    p.size = 32;
    p.dims = 3;
    const Phantom ph = makePhantom(p);
    std::vector<int> counts(kPhantomClusters, 0);
    for (auto l : ph.labels) ++counts[l];
    for (int k = 0; k < kPhantomClusters; ++k) EXPECT_GT(counts[std::size_t(k)], 0) << phantomLabelName(PhantomLabel(k));
    for (std::int64_t v = 0; v < ph.volume.voxelCount(); ++v) {
        const bool bg = ph.labels[std::size_t(v)] == 0;
        EXPECT_EQ(ph.volume.masked(v), bg);
        if (bg) {
            EXPECT_EQ(ph.volume.voxel(v)[0], 0.f);
        }
    }
    EXPECT_EQ(ph.tf.regionCount(), kPhantomClusters - 1);
}

TEST(Phantom, DefaultTfClassifiesMostVoxelsAsTheirStructure) {
    PhantomParams p;
    p.size = 24;
    p.dims = 4;
    const Phantom ph = makePhantom(p);
    std::int64_t right = 0, total = 0;
    for (std::int64_t v = 0; v < ph.volume.voxelCount(); ++v) {
        const int label = ph.labels[std::size_t(v)];
        if (label == 0) continue;
        ++total;
        right += ph.tf.materialAt(ph.embedding.normalized(v)) == label;
    }
    // Smooth blob boundaries blend between clusters, so not every voxel lies inside its box.
    EXPECT_GT(double(right) / double(total), 0.9);
}

TEST(Phantom, ClustersAreSeparatedInDataSpace) {
    PhantomParams p;
    p.size = 8;
    p.dims = 1; // D = 1 still separates the clusters along the only value
    const Phantom ph = makePhantom(p);
    for (int a = 0; a < kPhantomClusters; ++a)
        for (int b = a + 1; b < kPhantomClusters; ++b)
            EXPECT_GE(std::abs(ph.centres[std::size_t(a)][0] - ph.centres[std::size_t(b)][0]), 0.19f);
}

TEST(Phantom, WritesALoadableScene) {
    const auto dir = std::filesystem::temp_directory_path() / "mvr_phantom_test";
    std::filesystem::remove_all(dir);
    PhantomParams p;
    p.size = 12;
    p.dims = 6;
    const Phantom ph = makePhantom(p);
    const Scene s = writePhantom(ph, dir);
    ASSERT_TRUE(s.volume && s.embedding);
    EXPECT_EQ(s.volume->values(), ph.volume.values());
    EXPECT_EQ(s.volume->mask(), ph.volume.mask());
    EXPECT_EQ(s.embedding->raw(), ph.embedding.raw());
    EXPECT_EQ(s.tf, ph.tf);
    std::filesystem::remove_all(dir);
}

TEST(Phantom, ExtremeDims) {
    PhantomParams p;
    p.size = 4;
    p.dims = 550;
    const Phantom ph = makePhantom(p);
    EXPECT_EQ(ph.volume.dims(), 550);
    p.size = 1;
    p.dims = 1;
    EXPECT_EQ(makePhantom(p).volume.voxelCount(), 1);
}

namespace {
std::string fileBytes(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
} // namespace

// `mvr phantom` generates in two passes to hold less; its files must be the one-pass phantom's.
TEST(Phantom, TheTwoPassWriterWritesTheSameFilesByteForByte) {
    const auto base = std::filesystem::temp_directory_path() / ("mvr_phantom_passes_" + std::to_string(::getpid()));
    std::filesystem::remove_all(base);
    for (const auto& [size, dims] : std::vector<std::pair<int, int>>{{13, 5}, {8, 1}}) {
        PhantomParams p;
        p.size = size;
        p.dims = dims;
        p.seed = 7;
        const Phantom ph = makePhantom(p);
        writePhantomFiles(ph, base / "one");
        const PhantomWritten w = writePhantomInPasses(p, base / "two");
        for (const char* f : {"volume.nrrd", "embedding.npy", "mask.npy", "labels.npy", "scene.json"}) {
            const std::string a = fileBytes(base / "one" / f), b = fileBytes(base / "two" / f);
            EXPECT_FALSE(a.empty()) << f;
            EXPECT_TRUE(a == b) << f << " differs for " << size << "³ × " << dims;
        }
        EXPECT_EQ(w.masked, ph.volume.maskedCount());
        std::array<std::int64_t, kPhantomClusters> counts{};
        for (auto l : ph.labels) ++counts[l];
        EXPECT_EQ(w.labelCounts, counts);
        EXPECT_EQ(w.scene.tf, ph.tf);
        EXPECT_EQ(w.scene.volume, nullptr) << "the scene's data is not loaded back";
        std::filesystem::remove_all(base);
    }
}
