// Mapped embeddings (core/io/EmbeddingIO.cpp, core/Embedding.h): a native float32 (N, 2) .npy and
// a headerless .f32/.raw/.bin are the file's pages, not a copy; other dtypes and MVR_NO_MMAP=1 are
// read into RAM. Either way the positions, the bounds and the errors are those of the values
// written, checked here against the test's own copy of them.
#include "IoTestUtil.h"

#include "core/io/EmbeddingIO.h"
#include "core/io/Npy.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>

namespace mvr::io::test {
namespace {

class EmbeddingMapIo : public IoTest {};

std::vector<float> positions(std::size_t points) {
    std::vector<float> xy(2 * points);
    for (std::size_t i = 0; i < xy.size(); ++i) xy[i] = float(i % 1000) * 0.25f - float(i % 7) + (i % 2 ? 100.f : -3.f);
    return xy;
}

Embedding readUnmapped(const fs::path& p) {
    ::setenv("MVR_NO_MMAP", "1", 1);
    Embedding e = readEmbedding(p);
    ::unsetenv("MVR_NO_MMAP");
    return e;
}

TEST_F(EmbeddingMapIo, Float32NpyAndF32AreMappedAndEqualTheValuesWritten) {
    const std::vector<float> xy = positions(1000);
    writeNpyFloat32(path("e.npy"), xy.data(), {1000, 2});
    writeFile(path("e.f32"), bytesOf(xy));
    writeFile(path("e.bin"), bytesOf(xy));
    for (const char* name : {"e.npy", "e.f32", "e.bin"}) {
        SCOPED_TRACE(name);
        std::optional<Embedding> copy;
        {
            const Embedding e = readEmbedding(path(name), 1000);
            EXPECT_TRUE(e.mappedPositions());
            EXPECT_EQ(e.raw(), xy);
            copy = e; // the mapping outlives the Embedding it came from
        }
        EXPECT_EQ(copy->raw(), xy);
        const Embedding ram = readUnmapped(path(name));
        EXPECT_FALSE(ram.mappedPositions());
        EXPECT_EQ(ram.raw(), xy);
        EXPECT_EQ(ram.bounds().minX, copy->bounds().minX);
        EXPECT_EQ(ram.bounds().maxY, copy->bounds().maxY);
        EXPECT_EQ(ram.normalizedAll(), copy->normalizedAll());
    }
}

TEST_F(EmbeddingMapIo, OtherDtypesAreConvertedIntoRam) {
    const std::vector<double> xy = {0.5, -1, 2, 3};
    std::string h = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }";
    while ((10 + h.size() + 1) % 64) h += ' ';
    h += '\n';
    std::string bytes = "\x93NUMPY\x01";
    bytes += '\0';
    bytes += char(h.size() & 0xff);
    bytes += char(h.size() >> 8);
    writeFile(path("d.npy"), bytes + h + bytesOf(xy));
    const Embedding e = readEmbedding(path("d.npy"));
    EXPECT_FALSE(e.mappedPositions());
    EXPECT_EQ(e.raw(), (std::vector<float>{0.5f, -1.f, 2.f, 3.f}));
}

TEST_F(EmbeddingMapIo, NaNAndBoundsAreFoundPastTheFirstValidationChunk) {
    // 4.5 M points = 9 M floats: validation walks 8 M floats per chunk (core/Embedding.cpp), so
    // the largest x, the smallest y and the NaN are in the second chunk.
    const std::size_t n = 4'500'000;
    std::vector<float> xy = positions(n);
    xy[2 * 4'400'000] = 1e6f;
    xy[2 * 4'400'001 + 1] = -1e6f;
    writeNpyFloat32(path("big.npy"), xy.data(), {std::int64_t(n), 2});
    const Embedding e = readEmbedding(path("big.npy"));
    ASSERT_TRUE(e.mappedPositions());
    EXPECT_EQ(e.bounds().maxX, 1e6);
    EXPECT_EQ(e.bounds().minY, -1e6);
    EXPECT_EQ(e.at(4'400'000).x, 1e6f);
    xy[2 * 4'499'000 + 1] = std::numeric_limits<float>::quiet_NaN();
    writeNpyFloat32(path("nan.npy"), xy.data(), {std::int64_t(n), 2});
    const auto err = expectInputError([&] { (void)readEmbedding(path("nan.npy")); }, path("nan.npy"), "y");
    ASSERT_TRUE(err);
    EXPECT_TRUE(contains(err->what(), "NaN at point 4499000")) << err->what();
}

TEST_F(EmbeddingMapIo, ACountMismatchIsNamedBeforeMapping) {
    const std::vector<float> xy = positions(10);
    writeNpyFloat32(path("e.npy"), xy.data(), {10, 2});
    expectInputError([&] { (void)readEmbedding(path("e.npy"), 11); }, path("e.npy"), "N");
    writeFile(path("odd.f32"), std::string(12, '\0'));
    expectInputError([&] { (void)readEmbedding(path("odd.f32")); }, path("odd.f32"), "file length");
}

} // namespace
} // namespace mvr::io::test
