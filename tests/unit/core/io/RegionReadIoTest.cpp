// Memory-mapped reading and region-only reading (core/io/MappedVolume.h): for every format and
// on-disk layout, readVolume(file, region) must equal the old path's answer — the whole file read
// into RAM (MVR_NO_MMAP=1) and then cropped with extractRegion — value for value, with the same
// size, spacing, origin and names; the volumes that can be the mapping itself are mapped.
#include "GzipBytes.h"
#include "IoTestUtil.h"

#include "core/VolumeRegion.h"
#include "core/io/MappedVolume.h"
#include "core/io/NrrdFormat.h"
#include "core/io/RawFormat.h"
#include "core/io/VolumeIO.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace mvr::io::test {
namespace {

class RegionReadIo : public IoTest {};

// The reference: the whole file into RAM without a mapping, then the crop.
Volume readWithoutMapping(const fs::path& p, const VolumeRegion& r) {
    ::setenv("MVR_NO_MMAP", "1", 1);
    Volume whole = readVolume(p);
    ::unsetenv("MVR_NO_MMAP");
    EXPECT_FALSE(whole.mappedValues());
    return extractRegion(whole, r);
}

std::vector<VolumeRegion> someRegions() {
    std::vector<VolumeRegion> out(1); // the whole volume
    VolumeRegion box;
    box.min = {1, 2, 1};
    box.max = {6, -1, 4};
    out.push_back(box);
    VolumeRegion coarse; // f 2 over all of it
    coarse.downsample = 2;
    out.push_back(coarse);
    VolumeRegion boxCoarse = box; // f 3 in a box (the last block shorter)
    boxCoarse.downsample = 3;
    out.push_back(boxCoarse);
    VolumeRegion oneVoxel;
    oneVoxel.min = {6, 4, 4};
    oneVoxel.max = {7, 5, 5};
    out.push_back(oneVoxel);
    return out;
}

void expectRegionReadsMatch(const fs::path& p, bool wholeIsMapped) {
    for (const VolumeRegion& r : someRegions()) {
        SCOPED_TRACE(p.filename().string() + " region " + roiText(r) + " f " + std::to_string(r.downsample));
        VolumeSize full;
        const Volume got = readVolume(p, r, VolumeFormat::Auto, &full);
        const Volume want = readWithoutMapping(p, r);
        expectSameVolume(want, got);
        EXPECT_EQ(got.dimensionNames(), want.dimensionNames());
        EXPECT_EQ(full, (VolumeSize{7, 5, 6}));
        for (int k = 0; k < got.dims(); ++k) {
            EXPECT_EQ(got.range(k).min, want.range(k).min);
            EXPECT_EQ(got.range(k).max, want.range(k).max);
        }
        EXPECT_EQ(got.mappedValues(), r.whole() && wholeIsMapped);
    }
}

Volume namedSample(int dims) {
    Volume v = sampleVolume({7, 5, 6}, dims);
    v.setSpacing({0.5, 2.0, 1.25});
    v.setOrigin({-3.0, 4.0, 10.0});
    std::vector<std::string> names;
    for (int k = 0; k < dims; ++k) names.push_back("c" + std::to_string(k));
    v.setDimensionNames(names);
    return v;
}

TEST_F(RegionReadIo, RawFloat32IsMappedAndItsRegionsMatchTheCrop) {
    const fs::path p = path("v.raw");
    writeVolume(namedSample(3), p);
    expectRegionReadsMatch(p, true);
}

TEST_F(RegionReadIo, RawBigEndianUint16IsDecodedFromTheMapping) {
    std::vector<std::uint16_t> data(std::size_t(7 * 5 * 6 * 2));
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = std::uint16_t(i * 37 % 65521);
    const fs::path p = path("u16.raw");
    writeFile(p, bytesOf(data, /*bigEndian=*/true));
    writeFile(rawSidecarPath(p), R"({"size":[7,5,6],"dims":2,"dtype":"uint16","endian":"big","spacing":[1,2,3]})");
    expectRegionReadsMatch(p, false);
    // And against the numbers themselves: value k of voxel (x, y, z).
    VolumeRegion r;
    r.min = {2, 1, 3};
    r.max = {5, 4, 5};
    const Volume v = readVolume(p, r);
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 3; ++x)
                for (int k = 0; k < 2; ++k) {
                    const std::size_t i = std::size_t((((z + 3) * 5 + (y + 1)) * 7 + (x + 2)) * 2 + k);
                    EXPECT_EQ(v.at(x, y, z, k), float(data[i]));
                }
}

TEST_F(RegionReadIo, NrrdFloatIsMappedAndItsRegionsMatchTheCrop) {
    const fs::path p = path("v.nrrd");
    writeVolume(namedSample(4), p);
    // The writer pads the header so the floats start 4-byte aligned (a multiple of 64 bytes).
    const std::string text = readFile(p);
    const std::size_t blank = text.find("\n\n");
    ASSERT_NE(blank, std::string::npos);
    EXPECT_EQ((blank + 2) % 64, 0u);
    expectRegionReadsMatch(p, true);
}

TEST_F(RegionReadIo, NrrdScalarDetachedIsMapped) {
    const fs::path p = path("v.nhdr");
    writeVolume(namedSample(1), p);
    expectRegionReadsMatch(p, true);
}

TEST_F(RegionReadIo, NrrdComponentsLastBigEndianIsDecodedFromTheMapping) {
    // 4-D with the vector axis last (values[k][z][y][x]), big-endian int16, attached.
    std::vector<std::int16_t> data(std::size_t(7 * 5 * 6 * 3));
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = std::int16_t(int(i * 53 % 4001) - 2000);
    const std::string header = "NRRD0004\ntype: short\ndimension: 4\nsizes: 7 5 6 3\nkinds: space space space vector\n"
                               "endian: big\nencoding: raw\nspacings: 1 1 1 nan\n\n";
    const fs::path p = path("last.nrrd");
    writeFile(p, header + bytesOf(data, /*bigEndian=*/true));
    expectRegionReadsMatch(p, false);
}

TEST_F(RegionReadIo, NiftiScalarFloatIsMappedAndVectorsAreDecoded) {
    const fs::path one = path("one.nii"), three = path("three.nii");
    writeVolume(namedSample(1), one);
    writeVolume(namedSample(3), three);
    expectRegionReadsMatch(one, true);
    expectRegionReadsMatch(three, false); // NIfTI keeps each component as a brick: transposed
}

// Compressed data is streamed (io/StreamedVolume.h): decompressed once, only the region's rows
// kept. The reference reads it the previous way (MVR_NO_MMAP=1: Teem's own inflate for NRRD, the
// whole-file read for NIfTI), then crops; the whole read also equals the values written.
TEST_F(RegionReadIo, NiftiGzipIsStreamedAndItsRegionsMatchTheCrop) {
    const fs::path p = path("v.nii.gz");
    const Volume ref = namedSample(2);
    writeVolume(ref, p);
    expectRegionReadsMatch(p, false);
    expectSameVolume(ref, readVolume(p));
}

TEST_F(RegionReadIo, NiftiGzipScalarIsStreamedAndItsRegionsMatchTheCrop) {
    const fs::path p = path("one.nii.gz");
    writeVolume(namedSample(1), p);
    expectRegionReadsMatch(p, false);
}

TEST_F(RegionReadIo, NrrdGzipAndBzip2AreStreamedAndTheirRegionsMatchTeemsReadThenCrop) {
    for (const auto enc : {NrrdDataEncoding::Gzip, NrrdDataEncoding::Bzip2}) {
        for (const int dims : {1, 4}) {
            const fs::path p = path("v" + std::to_string(int(enc)) + "_" + std::to_string(dims) + ".nrrd");
            const Volume ref = namedSample(dims);
            writeNrrdVolume(ref, p, enc);
            EXPECT_NE(readFile(p).find(enc == NrrdDataEncoding::Gzip ? "encoding: gzip" : "encoding: bzip2"), std::string::npos);
            expectRegionReadsMatch(p, false);
            expectSameVolume(ref, readVolume(p));
            EXPECT_EQ(readVolume(p).dimensionNames(), ref.dimensionNames());
        }
    }
}

TEST_F(RegionReadIo, NrrdGzipRowsLongerThanTheChunkAreReadInPieces) {
    // A row of 20 000 voxels × 16 float values (1.28 MB) is read in pieces of 16 384 voxels
    // (io/StreamedVolume.h kStreamChunkBytes): regions across the piece boundary, and every 3rd voxel.
    const Volume ref = sampleVolume({20000, 2, 3}, 16);
    const fs::path p = path("wide.nrrd");
    writeNrrdVolume(ref, p, NrrdDataEncoding::Gzip);
    VolumeRegion across;
    across.min = {16000, 1, 0};
    across.max = {18000, 2, -1};
    VolumeRegion coarse;
    coarse.downsample = 3;
    for (const VolumeRegion& r : {VolumeRegion{}, across, coarse}) {
        SCOPED_TRACE(roiText(r) + " f " + std::to_string(r.downsample));
        expectSameVolume(extractRegion(ref, r), readVolume(p, r));
    }
}

TEST_F(RegionReadIo, NrrdGzipComponentsLastBigEndianDetachedWithLineSkipIsStreamed) {
    // 4-D with the vector axis last (values[k][z][y][x]), big-endian int16, in a detached gzip
    // file after two text lines ("line skip: 2").
    std::vector<std::int16_t> data(std::size_t(7 * 5 * 6 * 3));
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = std::int16_t(int(i * 53 % 4001) - 2000);
    writeFile(path("last.raw.gz"), "line one\nline two\n" + gzipBytes(bytesOf(data, /*bigEndian=*/true)));
    const fs::path p = path("last.nhdr");
    writeFile(p, "NRRD0004\ntype: short\ndimension: 4\nsizes: 7 5 6 3\nkinds: space space space vector\n"
                 "endian: big\nencoding: gzip\nline skip: 2\nspacings: 1 1 1 nan\ndata file: last.raw.gz\n");
    expectRegionReadsMatch(p, false);
    // And against the numbers themselves: value k of voxel (x, y, z) is data[((k·Z + z)·H + y)·W + x].
    VolumeRegion r;
    r.min = {2, 1, 3};
    r.max = {5, 4, 5};
    const Volume v = readVolume(p, r);
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 3; ++x)
                for (int k = 0; k < 3; ++k)
                    EXPECT_EQ(v.at(x, y, z, k), float(data[std::size_t(((k * 6 + z + 3) * 5 + y + 1) * 7 + x + 2)]));
}

TEST_F(RegionReadIo, TheMappingOutlivesTheVolumeItCameFromAndSurvivesGivingPagesBack) {
    const fs::path p = path("v.raw");
    const Volume ref = namedSample(3);
    writeVolume(ref, p);
    std::optional<Volume> copy;
    {
        const Volume v = readVolume(p);
        ASSERT_TRUE(v.mappedValues());
        copy = v;
    }
    copy->dropResidentValues(0, copy->voxelCount()); // the pages leave; reading them reads the file again
    expectSameVolume(ref, *copy);
}

TEST_F(RegionReadIo, NanInAMappedFileIsReportedWithItsVoxel) {
    Volume v = namedSample(2);
    const fs::path p = path("nan.raw");
    writeVolume(v, p);
    std::string bytes = readFile(p);
    put(bytes, std::size_t(((2 * 5 + 3) * 7 + 4) * 2 + 1) * 4, std::numeric_limits<float>::quiet_NaN());
    writeFile(p, bytes);
    const auto e = expectInputError([&] { (void)readVolume(p); }, p, "values");
    ASSERT_TRUE(e);
    EXPECT_NE(std::string(e->what()).find("NaN at voxel (4,3,2) dimension 1"), std::string::npos) << e->what();
    // A region without that voxel reads (only what is read is validated) …
    VolumeRegion r;
    r.max = {3, -1, -1};
    EXPECT_NO_THROW((void)readVolume(p, r));
    // … and one with it names the voxel in the region's coordinates.
    r.min = {2, 0, 0};
    r.max = {6, -1, -1};
    const auto e2 = expectInputError([&] { (void)readVolume(p, r); }, p, "values");
    ASSERT_TRUE(e2);
    EXPECT_NE(std::string(e2->what()).find("NaN at voxel (2,3,2) dimension 1"), std::string::npos) << e2->what();
}

TEST_F(RegionReadIo, ARegionOutsideTheFileNamesTheField) {
    const fs::path p = path("v.raw");
    writeVolume(namedSample(1), p);
    VolumeRegion r;
    r.min = {0, 0, 6};
    expectInputError([&] { (void)readVolume(p, r); }, p, "volume.region.min");
}

TEST_F(RegionReadIo, AShortFileIsRefusedBeforeAnythingIsMapped) {
    const fs::path p = path("short.nrrd");
    writeFile(p, "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nendian: little\n\n" + std::string(100, '\0'));
    expectInputError([&] { (void)readVolume(p); }, p, "file length");
}

} // namespace
} // namespace mvr::io::test
