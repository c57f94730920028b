#include "IoTestUtil.h"

#include "core/io/VolumeIO.h"

#include <cmath>
#include <limits>

namespace mvr::io::test {
namespace {

class RawVolumeIo : public IoTest {
protected:
    // Writes data plus sidecar; returns the data path.
    fs::path writeRaw(const std::string& name, const std::string& data, const std::string& sidecar) {
        const fs::path p = path(name);
        writeFile(p, data);
        writeFile(fs::path(p.string() + ".json"), sidecar);
        return p;
    }
};

TEST_F(RawVolumeIo, RoundTripIsExactIncludingSpacingOriginAndNames) {
    Volume v = sampleVolume({3, 4, 5}, 3);
    v.setSpacing({0.1, 1.0 / 3.0, 2.5}); // not float-representable: must survive as doubles
    v.setOrigin({-1.5, 1e-7, 12345.678});
    v.setDimensionNames({"alpha", "beta", "gamma"});
    const fs::path p = path("vol.raw");
    writeVolume(v, p);
    EXPECT_TRUE(fs::exists(path("vol.raw.json")));
    EXPECT_EQ(fs::file_size(p), 3u * 4 * 5 * 3 * 4);
    const Volume r = readVolume(p);
    expectSameVolume(v, r);
    EXPECT_EQ(r.dimensionNames(), v.dimensionNames());
    EXPECT_EQ(r.source(), p.string());
    // Interleaving: value(v, k) = values[v·D + k], x fastest.
    EXPECT_EQ(r.at(2, 3, 4, 1), v.values()[std::size_t(v.index(2, 3, 4) * 3 + 1)]);
}

TEST_F(RawVolumeIo, BinExtensionAndExplicitFormat) {
    const Volume v = sampleVolume({2, 2, 2}, 1);
    writeVolume(v, path("v.bin"));
    expectSameVolume(v, readVolume(path("v.bin")));
    writeVolume(v, path("v.dat"), VolumeFormat::Raw);
    expectSameVolume(v, readVolume(path("v.dat"), VolumeFormat::Raw));
}

TEST_F(RawVolumeIo, ReadsEveryDtypeInBothByteOrders) {
    // 2×1×1 voxels, D = 2: values 1, 2, 3, 250 (250 fits every type, int16 included).
    const std::vector<double> want = {1, 2, 3, 250};
    for (const bool big : {false, true}) {
        const std::string endian = big ? "big" : "little";
        auto check = [&](const std::string& dtype, const std::string& data) {
            SCOPED_TRACE(dtype + " " + endian);
            const fs::path p = writeRaw("d_" + dtype + "_" + endian + ".raw", data,
                                        R"({"size":[2,1,1],"dims":2,"dtype":")" + dtype + R"(","endian":")" + endian + R"("})");
            const Volume v = readVolume(p);
            ASSERT_EQ(v.values().size(), 4u);
            for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(v.values()[i], float(want[i]));
        };
        check("float32", bytesOf(std::vector<float>{1, 2, 3, 250}, big));
        check("float64", bytesOf(std::vector<double>{1, 2, 3, 250}, big));
        check("uint8", bytesOf(std::vector<std::uint8_t>{1, 2, 3, 250}, big));
        check("uint16", bytesOf(std::vector<std::uint16_t>{1, 2, 3, 250}, big));
        check("int16", bytesOf(std::vector<std::int16_t>{1, 2, 3, 250}, big));
        check("int32", bytesOf(std::vector<std::int32_t>{1, 2, 3, 250}, big));
        check("uint32", bytesOf(std::vector<std::uint32_t>{1, 2, 3, 250}, big));
    }
}

TEST_F(RawVolumeIo, EndianDefaultsToLittleAndNegativeIntegersDecode) {
    const fs::path p = writeRaw("n.raw", bytesOf(std::vector<std::int16_t>{-32768, -1, 0, 32767}),
                                R"({"size":[4,1,1],"dtype":"int16"})");
    const Volume v = readVolume(p);
    EXPECT_EQ(v.dims(), 1);
    EXPECT_EQ(v.values(), (std::vector<float>{-32768.f, -1.f, 0.f, 32767.f}));
    EXPECT_EQ(v.spacing(), glm::dvec3(1.0));
}

TEST_F(RawVolumeIo, TruncatedDataNamesExpectedAndFoundLength) {
    const fs::path p = writeRaw("t.raw", std::string(2 * 2 * 2 * 4 - 1, '\0'), R"({"size":[2,2,2],"dims":1,"dtype":"float32"})");
    const auto e = expectInputError([&] { readVolume(p); }, p, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "32 bytes")) << e->what();
    EXPECT_TRUE(contains(e->what(), "31 bytes")) << e->what();
}

TEST_F(RawVolumeIo, TooLongFileIsRejected) {
    const fs::path p = writeRaw("l.raw", std::string(2 * 2 * 2 * 2 + 1, '\0'), R"({"size":[2,2,2],"dtype":"uint16"})");
    const auto e = expectInputError([&] { readVolume(p); }, p, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "16 bytes")) << e->what();
    EXPECT_TRUE(contains(e->what(), "17 bytes")) << e->what();
}

TEST_F(RawVolumeIo, WrongDtypeStringNamesDtype) {
    const fs::path p = writeRaw("w.raw", std::string(8, '\0'), R"({"size":[2,1,1],"dtype":"float16"})");
    const auto e = expectInputError([&] { readVolume(p); }, path("w.raw.json"), "dtype");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "float16")) << e->what();
}

TEST_F(RawVolumeIo, UnknownSidecarKeyIsNamed) {
    const fs::path p = writeRaw("k.raw", std::string(8, '\0'), R"({"size":[2,1,1],"dtype":"float32","spacng":[1,1,1]})");
    const auto e = expectInputError([&] { readVolume(p); }, path("k.raw.json"), "spacng");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "unknown key")) << e->what();
}

TEST_F(RawVolumeIo, MissingSidecarIsNamed) {
    const fs::path p = path("s.raw");
    writeFile(p, std::string(8, '\0'));
    const auto e = expectInputError([&] { readVolume(p); }, p, "sidecar");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "s.raw.json")) << e->what();
}

TEST_F(RawVolumeIo, MissingDataFileIsNamed) {
    writeFile(path("gone.raw.json"), R"({"size":[1,1,1],"dtype":"float32"})");
    expectInputError([&] { readVolume(path("gone.raw")); }, path("gone.raw"), "file");
}

TEST_F(RawVolumeIo, MalformedSidecarFieldsAreNamed) {
    struct Case {
        std::string json, field;
    };
    const std::vector<Case> cases = {
        {R"({"size":[2,1,1],"dtype":"float32")", "json"},
        {R"([1,2])", "json"},
        {R"({"dtype":"float32"})", "size"},
        {R"({"size":[2,1],"dtype":"float32"})", "size"},
        {R"({"size":[2,1,1]})", "dtype"},
        {R"({"size":[2,1,1],"dtype":7})", "dtype"},
        {R"({"size":[1.5,1,1],"dtype":"float32"})", "size.x"},
        {R"({"size":[2,"1",1],"dtype":"float32"})", "size.y"},
        {R"({"size":[2,1,-1],"dtype":"float32"})", "size.z"},
        {R"({"size":[2,1,1],"dims":0,"dtype":"float32"})", "dims"},
        {R"({"size":[2,1,1],"dtype":"float32","endian":"middle"})", "endian"},
        {R"({"size":[2,1,1],"dtype":"float32","spacing":[1,0,1]})", "spacing[1]"},
        {R"({"size":[2,1,1],"dtype":"float32","spacing":[1,1]})", "spacing"},
        {R"({"size":[2,1,1],"dtype":"float32","origin":[1,1,"x"]})", "origin[2]"},
        {R"({"size":[2,1,1],"dtype":"float32","dim_names":["a","b"]})", "dim_names"},
        {R"({"size":[2,1,1],"dtype":"float32","dim_names":[3]})", "dim_names[0]"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.json);
        const fs::path p = writeRaw("m.raw", std::string(8, '\0'), c.json);
        expectInputError([&] { readVolume(p); }, path("m.raw.json"), c.field);
    }
}

TEST_F(RawVolumeIo, ADeeplyNestedSidecarValueIsAnErrorNotAStackOverflow) {
    // The error message used to dump() the value, which recurses once per level.
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const fs::path p = writeRaw("v.raw", std::string(8 * 8 * 8 * 4, '\0'),
                                R"({"size": [8, 8, 8], "dtype": "float32", "endian": )" + deep + "}");
    const auto e = expectInputError([&] { readVolume(p); }, fs::path(p.string() + ".json"), "endian");
    ASSERT_TRUE(e);
    EXPECT_LT(std::string(e->what()).size(), 400u) << "the message repeats the value";
}

TEST_F(RawVolumeIo, AbsurdExtentIsRejectedBeforeAllocating) {
    // W = 10^9 with a tiny data file: must be a header error, not a 4 GB allocation.
    const fs::path p = writeRaw("a.raw", std::string(4, '\0'), R"({"size":[1000000000,1,1],"dtype":"float32"})");
    const auto e = expectInputError([&] { readVolume(p); }, path("a.raw.json"), "size.x");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "1000000000")) << e->what();
    // Beyond int64 altogether.
    const fs::path q = writeRaw("b.raw", std::string(4, '\0'), R"({"size":[1,18446744073709551615,1],"dtype":"float32"})");
    expectInputError([&] { readVolume(q); }, path("b.raw.json"), "size.y");
}

TEST_F(RawVolumeIo, ValueCountOverflowIsRejectedBeforeAllocating) {
    // Each extent is legal, W·H·Z·D = 2^57 values is not (and would not fit in memory).
    const fs::path p = writeRaw("o.raw", std::string(4, '\0'), R"({"size":[32768,32768,32768],"dims":4096,"dtype":"float32"})");
    expectInputError([&] { readVolume(p); }, path("o.raw.json"), "size");
}

TEST_F(RawVolumeIo, NaNAndInfValuesAreRejected) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::string sidecar = R"({"size":[2,1,1],"dtype":"float32"})";
    auto e = expectInputError([&] { readVolume(writeRaw("nan.raw", bytesOf(std::vector<float>{1, nan}), sidecar)); }, path("nan.raw"), "values");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "NaN")) << e->what();
    e = expectInputError([&] { readVolume(writeRaw("inf.raw", bytesOf(std::vector<float>{-inf, 1}), sidecar)); }, path("inf.raw"), "values");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "Inf")) << e->what();
    // A finite float64 beyond float range becomes Inf, and is reported, not undefined behaviour.
    e = expectInputError([&] { readVolume(writeRaw("big.raw", bytesOf(std::vector<double>{1e300, 0}), R"({"size":[2,1,1],"dtype":"float64"})")); },
                         path("big.raw"), "values");
}

TEST_F(RawVolumeIo, UnknownExtensionIsAnInputError) {
    expectInputError([&] { readVolume(path("volume.xyz")); }, path("volume.xyz"), "extension");
    expectInputError([&] { (void)volumeFormatFromPath(path("volume")); }, path("volume"), "extension");
    EXPECT_EQ(volumeFormatFromPath("a/B.NII.GZ"), VolumeFormat::Nifti);
    EXPECT_EQ(volumeFormatFromPath("a/b.nhdr"), VolumeFormat::Nrrd);
    EXPECT_EQ(volumeFormatFromPath("a/b.bin"), VolumeFormat::Raw);
}

} // namespace
} // namespace mvr::io::test
