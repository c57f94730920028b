#include "IoTestUtil.h"

#include <sys/stat.h>

#include "core/io/VolumeIO.h"

#include <cmath>
#include <limits>

namespace mvr::io::test {
namespace {

class NrrdIo : public IoTest {};

TEST_F(NrrdIo, ScalarRoundTripIsExact) {
    Volume v = sampleVolume({5, 4, 3}, 1);
    v.setSpacing({0.1, 1.0 / 3.0, 2.5}); // doubles that need all 17 digits
    v.setOrigin({-1.5, 0.2, 1e6 + 0.1});
    const fs::path p = path("v.nrrd");
    writeVolume(v, p);
    const std::string text = readFile(p);
    EXPECT_TRUE(contains(text, "type: float")) << text.substr(0, 400);
    EXPECT_TRUE(contains(text, "encoding: raw")) << text.substr(0, 400);
    expectSameVolume(v, readVolume(p));
}

TEST_F(NrrdIo, MultivariateRoundTripPutsComponentsFirst) {
    Volume v = sampleVolume({3, 4, 2}, 4);
    v.setSpacing({0.5, 0.7, 0.9});
    const fs::path p = path("v4.nrrd");
    writeVolume(v, p);
    const std::string text = readFile(p);
    EXPECT_TRUE(contains(text, "sizes: 4 3 4 2")) << text.substr(0, 400);
    EXPECT_TRUE(contains(text, "kinds: vector space space space")) << text.substr(0, 400);
    const Volume r = readVolume(p);
    expectSameVolume(v, r);
    EXPECT_EQ(r.at(2, 3, 1, 3), v.at(2, 3, 1, 3));
}

// The dimension names survive a save (the studio saves generated data as NRRD): a key/value pair
// with the same JSON as the NIfTI comment extension; a volume without names of its own writes none.
TEST_F(NrrdIo, DimensionNamesRoundTripAndOtherKeysAreIgnored) {
    Volume v = sampleVolume({3, 2, 2}, 3);
    v.setDimensionNames({"CD3", "CD8 \"naive\"", "Ki-67\nline"});
    const fs::path p = path("named.nrrd");
    writeVolume(v, p);
    EXPECT_TRUE(contains(readFile(p), "mvr_datasets:=")) << readFile(p).substr(0, 400);
    EXPECT_EQ(readVolume(p).dimensionNames(), v.dimensionNames());
    const Volume plain = sampleVolume({3, 2, 2}, 3);
    writeVolume(plain, p);
    EXPECT_FALSE(contains(readFile(p), "mvr_datasets"));
    EXPECT_TRUE(readVolume(p).dimensionNames().empty());
    // Another tool's value under the key, or a wrong count: the defaults, no error.
    for (const std::string& other : {std::string("not json"), std::string(R"({"mvr_datasets": 1, "channels": ["a"]})")}) {
        writeVolume(v, p);
        std::string text = readFile(p);
        const std::string key = "mvr_datasets:=";
        const std::size_t at = text.find(key), end = text.find('\n', at);
        ASSERT_NE(at, std::string::npos);
        text.replace(at + key.size(), end - at - key.size(), other);
        writeFile(p, text);
        const Volume r = readVolume(p);
        EXPECT_TRUE(r.dimensionNames().empty()) << other;
        EXPECT_EQ(r.dims(), 3);
    }
}

TEST_F(NrrdIo, NhdrExtensionRoundTrips) {
    const Volume v = sampleVolume({2, 3, 4}, 2);
    writeVolume(v, path("v.nhdr"));
    expectSameVolume(v, readVolume(path("v.nhdr")));
}

TEST_F(NrrdIo, ComponentsOnLastAxisAreTransposedAndBigEndianSwapped) {
    // 2×1×1 voxels, 3 components on the last (slowest) axis, big-endian int16.
    const std::string header = "NRRD0004\ntype: short\ndimension: 4\nsizes: 2 1 1 3\n"
                               "kinds: space space space list\nspacings: 0.5 2 4 nan\nendian: big\nencoding: raw\n\n";
    const fs::path p = path("last.nrrd");
    writeFile(p, header + bytesOf(std::vector<std::int16_t>{1, 2, 10, 20, -100, 200}, /*bigEndian=*/true));
    const Volume v = readVolume(p);
    EXPECT_EQ(v.size(), (VolumeSize{2, 1, 1}));
    ASSERT_EQ(v.dims(), 3);
    EXPECT_EQ(v.values(), (std::vector<float>{1, 10, -100, 2, 20, 200}));
    EXPECT_EQ(v.spacing(), glm::dvec3(0.5, 2.0, 4.0));
}

TEST_F(NrrdIo, ComponentsFirstWithoutKindsIsTheDefault) {
    const std::string header = "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 2 1 1\nencoding: raw\n\n";
    const fs::path p = path("first.nrrd");
    writeFile(p, header + bytesOf(std::vector<std::uint8_t>{1, 2, 3, 4}));
    const Volume v = readVolume(p);
    EXPECT_EQ(v.size(), (VolumeSize{2, 1, 1}));
    EXPECT_EQ(v.dims(), 2);
    EXPECT_EQ(v.values(), (std::vector<float>{1, 2, 3, 4}));
}

TEST_F(NrrdIo, SpacingFromSpaceDirectionsAndOrigin) {
    const std::string header = "NRRD0004\ntype: double\ndimension: 3\nsizes: 2 1 1\nspace dimension: 3\n"
                               "space directions: (0,0,-3) (0,0.25,0) (2,0,0)\nspace origin: (1,2,3)\nendian: little\nencoding: ascii\n\n";
    const fs::path p = path("dir.nrrd");
    writeFile(p, header + "1.5 -2.5\n");
    const Volume v = readVolume(p);
    EXPECT_EQ(v.values(), (std::vector<float>{1.5f, -2.5f}));
    EXPECT_EQ(v.spacing(), glm::dvec3(3.0, 0.25, 2.0));
    EXPECT_EQ(v.origin(), glm::dvec3(1.0, 2.0, 3.0));
}

TEST_F(NrrdIo, TruncatedDataIsAnInputError) {
    writeVolume(sampleVolume({4, 4, 4}, 1), path("full.nrrd"));
    std::string bytes = readFile(path("full.nrrd"));
    bytes.resize(bytes.size() - 3);
    const fs::path p = path("cut.nrrd");
    writeFile(p, bytes);
    expectInputError([&] { readVolume(p); }, p, "file length"); // refused by the length check before Teem (the data is mapped)
}

TEST_F(NrrdIo, AbsurdSizesAreRejectedBeforeAllocating) {
    const fs::path p = path("huge.nrrd");
    writeFile(p, "NRRD0004\ntype: float\ndimension: 3\nsizes: 1000000000 1 1\nendian: little\nencoding: raw\n\n" + std::string(16, '\0'));
    const auto e = expectInputError([&] { readVolume(p); }, p, "size.x");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "1000000000")) << e->what();
    const fs::path q = path("overflow.nrrd");
    writeFile(q, "NRRD0004\ntype: float\ndimension: 4\nsizes: 4096 32768 32768 32768\nendian: little\nencoding: raw\n\n" + std::string(16, '\0'));
    expectInputError([&] { readVolume(q); }, q, "size");
}

TEST_F(NrrdIo, TinyFileClaimingGigabytesFailsBeforeTeemAllocates) {
    const fs::path p = path("claim.nrrd");
    writeFile(p, "NRRD0004\ntype: float\ndimension: 3\nsizes: 1024 1024 256\nendian: little\nencoding: raw\n\n" + std::string(16, '\0'));
    const auto e = expectInputError([&] { readVolume(p); }, p, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), std::to_string(1024ull * 1024 * 256 * 4))) << e->what();
}

TEST_F(NrrdIo, EveryEncodingAndDetachedDataMustHoldTheClaimedSizeBeforeTeemAllocates) {
    // 1 GiB claimed; Teem would allocate (and for gzip, fill) it before finding the data short.
    const std::string head = "NRRD0004\ntype: float\ndimension: 3\nsizes: 1024 1024 256\nendian: little\n";
    const fs::path gz = path("gz.nrrd");
    writeFile(gz, head + "encoding: gzip\n\n" + std::string(64, '\x1f'));
    auto e = expectInputError([&] { readVolume(gz); }, gz, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "gzip")) << e->what();
    const fs::path ascii = path("ascii.nrrd");
    writeFile(ascii, head + "encoding: ascii\n\n1 2 3\n");
    expectInputError([&] { readVolume(ascii); }, ascii, "file length");
    writeFile(path("small.raw"), std::string(64, '\0'));
    const fs::path det = path("det.nhdr");
    writeFile(det, head + "encoding: raw\ndata file: small.raw\n");
    e = expectInputError([&] { readVolume(det); }, det, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), std::to_string(1024ull * 1024 * 256 * 4))) << e->what();
    // A data file that is not a regular file (endless, or a device) is not read at all.
    const fs::path dev = path("dev.nhdr");
    writeFile(dev, "NRRD0004\ntype: float\ndimension: 3\nsizes: 8 8 8\nendian: little\nencoding: raw\ndata file: /dev/zero\n");
    expectInputError([&] { readVolume(dev); }, dev, "data file");
    // A FIFO is refused before Teem opens it (opening one blocks until a writer comes).
    const fs::path fifo = path("pipe.raw");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const fs::path viaFifo = path("fifo.nhdr");
    writeFile(viaFifo, "NRRD0004\ntype: float\ndimension: 3\nsizes: 8 8 8\nendian: little\nencoding: raw\ndata file: pipe.raw\n");
    expectInputError([&] { readVolume(viaFifo); }, viaFifo, "data file");
    const fs::path viaList = path("list.nhdr");
    writeFile(viaList, "NRRD0004\ntype: float\ndimension: 3\nsizes: 8 8 8\nendian: little\nencoding: raw\ndata file: LIST\npipe.raw\n");
    expectInputError([&] { readVolume(viaList); }, viaList, "data file");
}

TEST_F(NrrdIo, NumberedDataFilesAreReadAndTheirFormatIsChecked) {
    // "data file: slice%d.raw 0 3 1 2": four 2-D slices of an 8×8×4 volume (more data than the
    // header file holds: its length was checked instead of the slices').
    std::vector<float> all;
    for (int z = 0; z < 4; ++z) {
        std::vector<float> slice(64);
        for (int i = 0; i < 64; ++i) slice[std::size_t(i)] = float(z) + 0.01f * float(i);
        writeFile(path("slice" + std::to_string(z) + ".raw"), bytesOf(slice));
        all.insert(all.end(), slice.begin(), slice.end());
    }
    const std::string head = "NRRD0004\ntype: float\ndimension: 3\nsizes: 8 8 4\nendian: little\nencoding: raw\n";
    const fs::path p = path("multi.nhdr");
    writeFile(p, head + "data file: slice%d.raw 0 3 1 2\n");
    EXPECT_EQ(readVolume(p).values(), all);
    // Only one integer conversion reaches snprintf (the format is the file's text).
    const fs::path bad = path("fmt.nhdr");
    writeFile(bad, head + "data file: slice%d%s.raw 0 3 1 2\n");
    EXPECT_THROW(readVolume(bad), InputError);
}

TEST_F(NrrdIo, WrongDimensionIsRejected) {
    const fs::path p = path("2d.nrrd");
    writeFile(p, "NRRD0004\ntype: float\ndimension: 2\nsizes: 2 2\nendian: little\nencoding: raw\n\n" + std::string(16, '\0'));
    expectInputError([&] { readVolume(p); }, p, "dimension");
}

TEST_F(NrrdIo, NaNAndInfAreRejected) {
    const std::string header = "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nendian: little\nencoding: raw\n\n";
    writeFile(path("nan.nrrd"), header + bytesOf(std::vector<float>{std::numeric_limits<float>::quiet_NaN(), 0.f}));
    auto e = expectInputError([&] { readVolume(path("nan.nrrd")); }, path("nan.nrrd"), "values");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "NaN"));
    writeFile(path("inf.nrrd"), header + bytesOf(std::vector<float>{0.f, -std::numeric_limits<float>::infinity()}));
    e = expectInputError([&] { readVolume(path("inf.nrrd")); }, path("inf.nrrd"), "values");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "Inf"));
}

TEST_F(NrrdIo, GarbageHeaderIsAnInputError) {
    writeFile(path("junk.nrrd"), "this is not a nrrd\n");
    expectInputError([&] { readVolume(path("junk.nrrd")); }, path("junk.nrrd"), "header");
    writeFile(path("badtype.nrrd"), "NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\n");
    expectInputError([&] { readVolume(path("badtype.nrrd")); }, path("badtype.nrrd"), "header");
    expectInputError([&] { readVolume(path("missing.nrrd")); }, path("missing.nrrd"), "file");
}

} // namespace
} // namespace mvr::io::test
