#include "IoTestUtil.h"

#include "core/io/VolumeIO.h"

#include <zlib.h>

#include <cmath>
#include <limits>

namespace mvr::io::test {
namespace {

// A NIfTI-1 single-file header built by hand (offsets from nifti1.h), so the reader is tested
// against bytes the library writer did not produce: other datatypes, scaling, byte order, 5-D.
struct Nifti1Header {
    std::int16_t dim[8] = {3, 1, 1, 1, 1, 1, 1, 1};
    float voxOffset = 352.f;
    std::int16_t datatype = 16, bitpix = 32;
    float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    float sclSlope = 0, sclInter = 0;
    std::int16_t qformCode = 0;
    float qoffset[3] = {0, 0, 0};
    bool bigEndian = false;

    std::string bytes() const {
        std::string h(352, '\0');
        const bool be = bigEndian;
        put<std::int32_t>(h, 0, 348, be);
        for (int i = 0; i < 8; ++i) put<std::int16_t>(h, std::size_t(40 + 2 * i), dim[i], be);
        put<std::int16_t>(h, 70, datatype, be);
        put<std::int16_t>(h, 72, bitpix, be);
        for (int i = 0; i < 8; ++i) put<float>(h, std::size_t(76 + 4 * i), pixdim[i], be);
        put<float>(h, 108, voxOffset, be);
        put<float>(h, 112, sclSlope, be);
        put<float>(h, 116, sclInter, be);
        put<std::int16_t>(h, 252, qformCode, be);
        for (int i = 0; i < 3; ++i) put<float>(h, std::size_t(268 + 4 * i), qoffset[i], be);
        h.replace(344, 4, std::string("n+1\0", 4));
        return h;
    }
};

// The first fields of a NIfTI-2 header (offsets from nifti2.h); everything else zero.
std::string nifti2Header(const std::int64_t (&dim)[8], std::int16_t datatype, std::int16_t bitpix) {
    std::string h(544, '\0');
    put<std::int32_t>(h, 0, 540);
    h.replace(4, 8, std::string("n+2\0\r\n\032\n", 8));
    put<std::int16_t>(h, 12, datatype);
    put<std::int16_t>(h, 14, bitpix);
    for (int i = 0; i < 8; ++i) put<std::int64_t>(h, std::size_t(16 + 8 * i), dim[i]);
    for (int i = 0; i < 8; ++i) put<double>(h, std::size_t(104 + 8 * i), 1.0);
    put<std::int64_t>(h, 168, 544); // vox_offset
    return h;
}

class NiftiIo : public IoTest {};

TEST_F(NiftiIo, ScalarRoundTripIsExact) {
    Volume v = sampleVolume({5, 4, 3}, 1);
    v.setSpacing({0.5, 1.25, 2.0});
    v.setOrigin({-10.5, 3.25, 7.0});
    const fs::path p = path("v.nii");
    writeVolume(v, p);
    const Volume r = readVolume(p);
    expectSameVolume(v, r);
    EXPECT_TRUE(r.dimensionNames().empty());
    EXPECT_EQ(fs::file_size(p), 352u + 5 * 4 * 3 * 4); // NIfTI-1, float32
}

// Saved names come back (a comment extension like datasets-scripts writes; the data moves behind
// it, on a 16-byte boundary), also through gzip.
TEST_F(NiftiIo, DimensionNamesRoundTripInACommentExtension) {
    Volume v = sampleVolume({4, 3, 2}, 3);
    v.setDimensionNames({"CD3", "CD8 \"naive\"", "Ki-67"});
    for (const char* name : {"named.nii", "named.nii.gz"}) {
        const fs::path p = path(name);
        writeVolume(v, p);
        const Volume r = readVolume(p);
        expectSameVolume(v, r);
        EXPECT_EQ(r.dimensionNames(), v.dimensionNames()) << name;
    }
    const std::uintmax_t size = fs::file_size(path("named.nii"));
    EXPECT_GT(size, 352u + 4 * 3 * 2 * 3 * 4);
    EXPECT_EQ((size - 4 * 3 * 2 * 3 * 4) % 16, 0u);
}

TEST_F(NiftiIo, MultivariateRoundTripIsExact) {
    Volume v = sampleVolume({4, 3, 2}, 5);
    v.setSpacing({0.75, 0.75, 3.0});
    writeVolume(v, path("v4.nii"));
    const Volume r = readVolume(path("v4.nii"));
    expectSameVolume(v, r);
    EXPECT_EQ(r.at(3, 2, 1, 4), v.at(3, 2, 1, 4));
}

TEST_F(NiftiIo, GzipRoundTripIsExact) {
    Volume v = sampleVolume({6, 5, 4}, 2);
    v.setSpacing({1.5, 2.5, 0.25});
    const fs::path p = path("v.nii.gz");
    writeVolume(v, p);
    const std::string bytes = readFile(p);
    ASSERT_GE(bytes.size(), 2u);
    EXPECT_EQ(std::uint8_t(bytes[0]), 0x1f); // gzip magic
    EXPECT_EQ(std::uint8_t(bytes[1]), 0x8b);
    expectSameVolume(v, readVolume(p));
}

TEST_F(NiftiIo, Int16WithSlopeAndInterceptIsScaled) {
    for (const bool big : {false, true}) {
        SCOPED_TRACE(big ? "big-endian" : "little-endian");
        Nifti1Header h;
        h.dim[0] = 3, h.dim[1] = 3, h.dim[2] = 2, h.dim[3] = 1;
        h.datatype = 4, h.bitpix = 16; // DT_INT16
        h.sclSlope = 0.5f, h.sclInter = -10.f;
        h.pixdim[1] = 0.8f, h.pixdim[2] = 1.5f, h.pixdim[3] = 4.f;
        h.bigEndian = big;
        const std::vector<std::int16_t> raw = {0, 1, 2, -4, 300, -32768};
        const fs::path p = path(big ? "be.nii" : "le.nii");
        writeFile(p, h.bytes() + bytesOf(raw, big));
        const Volume v = readVolume(p);
        ASSERT_EQ(v.size(), (VolumeSize{3, 2, 1}));
        ASSERT_EQ(v.dims(), 1);
        for (std::size_t i = 0; i < raw.size(); ++i) EXPECT_EQ(v.values()[i], float(raw[i] * 0.5 - 10.0)) << i;
        EXPECT_EQ(v.spacing(), glm::dvec3(double(0.8f), 1.5, 4.0));
    }
}

TEST_F(NiftiIo, ZeroSlopeMeansUnscaledAndUint8Reads) {
    Nifti1Header h;
    h.dim[0] = 3, h.dim[1] = 4;
    h.datatype = 2, h.bitpix = 8; // DT_UINT8
    h.sclSlope = 0.f, h.sclInter = 100.f; // slope 0: scaling off, intercept ignored
    h.pixdim[1] = 0.f, h.pixdim[2] = -2.f; // careless pixdims: 0 → 1, negative → magnitude
    const fs::path p = path("u8.nii");
    writeFile(p, h.bytes() + bytesOf(std::vector<std::uint8_t>{0, 7, 200, 255}));
    const Volume v = readVolume(p);
    EXPECT_EQ(v.values(), (std::vector<float>{0, 7, 200, 255}));
    EXPECT_EQ(v.spacing(), glm::dvec3(1.0, 2.0, 1.0));
}

TEST_F(NiftiIo, FiveDimensionalVectorLayoutAndFloat64) {
    // X,Y,Z,1,D (the NIfTI vector-intent layout): 2×1×1 voxels, D = 3, stored brick by brick.
    Nifti1Header h;
    h.dim[0] = 5, h.dim[1] = 2, h.dim[4] = 1, h.dim[5] = 3;
    h.datatype = 64, h.bitpix = 64; // DT_FLOAT64
    const fs::path p = path("v5.nii");
    writeFile(p, h.bytes() + bytesOf(std::vector<double>{1, 2, 10, 20, 100, 200}));
    const Volume v = readVolume(p);
    EXPECT_EQ(v.size(), (VolumeSize{2, 1, 1}));
    ASSERT_EQ(v.dims(), 3);
    EXPECT_EQ(v.values(), (std::vector<float>{1, 10, 100, 2, 20, 200})); // interleaved
}

TEST_F(NiftiIo, BothDim4AndDim5AboveOneIsRejected) {
    Nifti1Header h;
    h.dim[0] = 5, h.dim[4] = 2, h.dim[5] = 2;
    const fs::path p = path("bad5.nii");
    writeFile(p, h.bytes() + std::string(4 * 4, '\0'));
    expectInputError([&] { readVolume(p); }, p, "dim");
}

TEST_F(NiftiIo, NonScalarDatatypeIsRejected) {
    Nifti1Header h;
    h.dim[1] = 2;
    h.datatype = 128, h.bitpix = 24; // DT_RGB24
    const fs::path p = path("rgb.nii");
    writeFile(p, h.bytes() + std::string(6, '\0'));
    const auto e = expectInputError([&] { readVolume(p); }, p, "datatype");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "RGB")) << e->what();
}

TEST_F(NiftiIo, TruncatedDataNamesTheLength) {
    writeVolume(sampleVolume({4, 4, 4}, 2), path("full.nii"));
    std::string bytes = readFile(path("full.nii"));
    bytes.resize(bytes.size() - 5);
    const fs::path p = path("cut.nii");
    writeFile(p, bytes);
    const auto e = expectInputError([&] { readVolume(p); }, p, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), std::to_string(352 + 4 * 4 * 4 * 2 * 4) + " bytes")) << e->what();
}

TEST_F(NiftiIo, TruncatedGzipIsAnInputError) {
    writeVolume(sampleVolume({8, 8, 8}, 1), path("full.nii.gz"));
    std::string bytes = readFile(path("full.nii.gz"));
    bytes.resize(bytes.size() / 2);
    const fs::path p = path("cut.nii.gz");
    writeFile(p, bytes);
    EXPECT_THROW(readVolume(p), InputError);
}

TEST_F(NiftiIo, TinyFilesClaimingGigabytesFailOnLength) {
    // 1024·1024·256 float32 = 1 GiB claimed, 64 bytes present.
    Nifti1Header h;
    h.dim[0] = 3, h.dim[1] = 1024, h.dim[2] = 1024, h.dim[3] = 256;
    const std::string bytes = h.bytes() + std::string(64, '\0');
    const fs::path plain = path("claim.nii");
    writeFile(plain, bytes);
    expectInputError([&] { readVolume(plain); }, plain, "file length");
    // Compressed, the length is only known by decompressing: still a length error, not 1 GiB allocated up front.
    const fs::path gz = path("claim.nii.gz");
    gzFile g = gzopen(gz.c_str(), "wb");
    ASSERT_NE(g, nullptr);
    ASSERT_EQ(gzwrite(g, bytes.data(), unsigned(bytes.size())), int(bytes.size()));
    gzclose(g);
    expectInputError([&] { readVolume(gz); }, gz, "file length");
}

TEST_F(NiftiIo, AVoxOffsetInsideTheHeaderIsRejectedNotReadOneVoxelOff) {
    // nifticlib turns 0, negative, NaN or 348 into 348 and would read the 4 extension-flag bytes
    // as voxel 0, shifting every value by one voxel.
    std::vector<float> values(8);
    for (int i = 0; i < 8; ++i) values[std::size_t(i)] = float(i + 1);
    for (const float off : {0.f, -5.f, std::numeric_limits<float>::quiet_NaN(), 348.f}) {
        Nifti1Header h;
        h.dim[0] = 3, h.dim[1] = 2, h.dim[2] = 2, h.dim[3] = 2;
        h.voxOffset = off;
        const fs::path p = path("off.nii");
        writeFile(p, h.bytes() + bytesOf(values));
        expectInputError([&] { readVolume(p); }, p, "vox_offset");
    }
    Nifti1Header ok;
    ok.dim[0] = 3, ok.dim[1] = 2, ok.dim[2] = 2, ok.dim[3] = 2;
    const fs::path p = path("ok.nii");
    writeFile(p, ok.bytes() + bytesOf(values));
    EXPECT_EQ(readVolume(p).values(), values);
}

// datasets-scripts stores channel names in a comment extension (volume.py write_nifti); they are
// the volume's dimension names (the MIP list, mvr info) — not dim0, dim1, ….
TEST_F(NiftiIo, ChannelNamesOfTheMvrExtensionAreRead) {
    auto file = [&](const std::string& json) {
        std::string ext = json;
        while ((ext.size() + 8) % 16) ext += ' ';
        Nifti1Header h;
        h.dim[0] = 4, h.dim[1] = 2, h.dim[2] = 1, h.dim[3] = 1, h.dim[4] = 3;
        h.voxOffset = float(352 + 8 + ext.size());
        std::string bytes = h.bytes();
        bytes[348] = 1; // an extension follows
        std::string e(8, '\0');
        put<std::int32_t>(e, 0, std::int32_t(8 + ext.size()));
        put<std::int32_t>(e, 4, 6); // NIFTI_ECODE_COMMENT
        std::vector<float> values(6, 1.f);
        return bytes + e + ext + bytesOf(values);
    };
    const fs::path p = path("named.nii");
    writeFile(p, file(R"({"mvr_datasets": 1, "channels": ["CD3", "CD8", "CD20"]})"));
    EXPECT_EQ(readVolume(p).dimensionNames(), (std::vector<std::string>{"CD3", "CD8", "CD20"}));
    // Another tool's comment, a wrong count or no JSON at all: the default names, no error.
    for (const std::string& other : std::vector<std::string>{R"({"channels": ["a", "b", "c"]})",
                                                            R"({"mvr_datasets": 1, "channels": ["a"]})", "just a comment"}) {
        writeFile(p, file(other));
        const Volume v = readVolume(p);
        EXPECT_NE(v.dimensionNames(), (std::vector<std::string>{"a", "b", "c"})) << other;
        EXPECT_EQ(v.dims(), 3);
    }
}

TEST_F(NiftiIo, HugeDimsAreRejectedBeforeAllocating) {
    // 32767³ voxels × 4096 values: every field is legal NIfTI-1, the product is absurd.
    Nifti1Header h;
    h.dim[0] = 4, h.dim[1] = 32767, h.dim[2] = 32767, h.dim[3] = 32767, h.dim[4] = 4096;
    const fs::path p = path("huge.nii");
    writeFile(p, h.bytes() + std::string(64, '\0'));
    expectInputError([&] { readVolume(p); }, p, "size");
}

TEST_F(NiftiIo, Nifti2IsReadAndUsedForExtentsBeyondInt16) {
    const std::int64_t dim[8] = {3, 2, 2, 1, 1, 1, 1, 1};
    writeFile(path("n2.nii"), nifti2Header(dim, 512, 16) + bytesOf(std::vector<std::uint16_t>{1, 2, 3, 65535})); // DT_UINT16
    EXPECT_EQ(readVolume(path("n2.nii")).values(), (std::vector<float>{1, 2, 3, 65535}));
    // 32768 voxels wide does not fit NIfTI-1's int16 dim: the writer switches to NIfTI-2.
    Volume wide = sampleVolume({32768, 1, 1}, 1);
    wide.setSpacing({0.1, 0.2, 0.3}); // NIfTI-2 stores doubles: exact even when not float-representable
    writeVolume(wide, path("wide.nii"));
    EXPECT_EQ(readFile(path("wide.nii")).substr(4, 3), "n+2");
    expectSameVolume(wide, readVolume(path("wide.nii")));
}

TEST_F(NiftiIo, AbsurdNifti2ExtentIsRejectedBeforeAllocating) {
    const std::int64_t dim[8] = {3, 1000000000, 1, 1, 1, 1, 1, 1};
    const fs::path p = path("absurd.nii");
    writeFile(p, nifti2Header(dim, 16, 32) + std::string(16, '\0'));
    const auto e = expectInputError([&] { readVolume(p); }, p, "size.x");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "1000000000")) << e->what();
}

TEST_F(NiftiIo, NaNAndInfAreRejected) {
    for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        Nifti1Header h;
        h.dim[1] = 3;
        const fs::path p = path(std::isnan(bad) ? "nan.nii" : "inf.nii");
        writeFile(p, h.bytes() + bytesOf(std::vector<float>{0.f, bad, 1.f}));
        const auto e = expectInputError([&] { readVolume(p); }, p, "values");
        ASSERT_TRUE(e);
        EXPECT_TRUE(contains(e->what(), std::isnan(bad) ? "NaN" : "Inf")) << e->what();
    }
}

TEST_F(NiftiIo, GarbageAndMissingFilesAreInputErrors) {
    writeFile(path("junk.nii"), std::string(400, 'x'));
    expectInputError([&] { readVolume(path("junk.nii")); }, path("junk.nii"), "header");
    writeFile(path("tiny.nii"), "abc");
    expectInputError([&] { readVolume(path("tiny.nii")); }, path("tiny.nii"), "header");
    expectInputError([&] { readVolume(path("missing.nii")); }, path("missing.nii"), "file");
}

} // namespace
} // namespace mvr::io::test
