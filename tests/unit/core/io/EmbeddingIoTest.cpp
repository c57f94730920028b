#include "IoTestUtil.h"

#include "core/io/EmbeddingIO.h"

#include <cmath>
#include <limits>

namespace mvr::io::test {
namespace {

std::string npyBytes(const std::string& descr, const std::string& shape, const std::string& data) {
    std::string h = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
    while ((10 + h.size() + 1) % 64) h += ' ';
    h += '\n';
    std::string out = "\x93NUMPY\x01";
    out += '\0';
    out += char(h.size() & 0xff);
    out += char(h.size() >> 8);
    return out + h + data;
}

Embedding sampleEmbedding() {
    return Embedding({0.1f, -2.f, 3.3333333f, 1e-20f, -7.5e10f, 0.f, 1.f / 3.f, 123456.79f}, "sample");
}

class EmbeddingIo : public IoTest {};

TEST_F(EmbeddingIo, RoundTripIsExactForEveryFormat) {
    const Embedding e = sampleEmbedding();
    for (const char* name : {"e.npy", "e.csv", "e.f32"}) {
        SCOPED_TRACE(name);
        writeEmbedding(e, path(name));
        const Embedding r = readEmbedding(path(name), 4);
        EXPECT_EQ(r.raw(), e.raw());
        EXPECT_EQ(r.source(), path(name).string());
    }
    EXPECT_EQ(fs::file_size(path("e.f32")), 4u * 2 * 4);
}

TEST_F(EmbeddingIo, RawAndBinAreLittleEndianFloatPairs) {
    writeFile(path("e.raw"), bytesOf(std::vector<float>{1, 2, 3, 4}));
    EXPECT_EQ(readEmbedding(path("e.raw")).raw(), (std::vector<float>{1, 2, 3, 4}));
    writeFile(path("e.BIN"), bytesOf(std::vector<float>{5, 6}));
    EXPECT_EQ(readEmbedding(path("e.BIN")).size(), 1);
}

TEST_F(EmbeddingIo, NpyFloat64BigEndianIsAccepted) {
    writeFile(path("d.npy"), npyBytes(">f8", "(2, 2)", bytesOf(std::vector<double>{0.5, -1, 2, 3}, true)));
    EXPECT_EQ(readEmbedding(path("d.npy")).raw(), (std::vector<float>{0.5f, -1.f, 2.f, 3.f}));
}

TEST_F(EmbeddingIo, WrongNpyShapeIsNamed) {
    writeFile(path("n3.npy"), npyBytes("<f4", "(2, 3)", std::string(24, '\0')));
    const auto e = expectInputError([&] { readEmbedding(path("n3.npy")); }, path("n3.npy"), "shape");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "(2, 3)")) << e->what();
    writeFile(path("flat.npy"), npyBytes("<f4", "(4,)", std::string(16, '\0')));
    expectInputError([&] { readEmbedding(path("flat.npy")); }, path("flat.npy"), "shape");
}

TEST_F(EmbeddingIo, IntegerNpyIsRejected) {
    writeFile(path("i.npy"), npyBytes("<i4", "(1, 2)", std::string(8, '\0')));
    expectInputError([&] { readEmbedding(path("i.npy")); }, path("i.npy"), "dtype");
}

TEST_F(EmbeddingIo, MismatchedNIsNamedForEveryFormat) {
    const Embedding e = sampleEmbedding();
    for (const char* name : {"e.npy", "e.csv", "e.f32"}) {
        SCOPED_TRACE(name);
        writeEmbedding(e, path(name));
        const auto err = expectInputError([&] { readEmbedding(path(name), 5); }, path(name), "N");
        ASSERT_TRUE(err);
        EXPECT_TRUE(contains(err->what(), "5 points")) << err->what();
        EXPECT_TRUE(contains(err->what(), "4 points")) << err->what();
    }
}

TEST_F(EmbeddingIo, CsvAcceptsHeadersSeparatorsAndLineEndings) {
    const std::vector<float> want = {1, 2, -3.5f, 4e3f, 0.25f, 6};
    const std::vector<std::string> files = {
        "x,y\n1,2\n-3.5,4e3\n0.25,6\n",
        "1;2\r\n-3.5 ; 4e3\r\n+0.25;6\r\n",
        "\xEF\xBB\xBF# comment\n\n 1  2\n-3.5\t4e3\n0.25 6\n\n",
        "\"x\",\"y\"\n1, 2\n-3.5, 4000\n0.25, 6",
    };
    for (std::size_t i = 0; i < files.size(); ++i) {
        SCOPED_TRACE(files[i]);
        const fs::path p = path("c" + std::to_string(i) + ".csv");
        writeFile(p, files[i]);
        EXPECT_EQ(readEmbedding(p, 3).raw(), want);
    }
}

TEST_F(EmbeddingIo, CsvNonNumericCellNamesTheLine) {
    writeFile(path("bad.csv"), "x,y\n1,2\n3,4\n5,abc\n");
    const auto e = expectInputError([&] { readEmbedding(path("bad.csv")); }, path("bad.csv"), "line 4, column 2");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "abc")) << e->what();
}

TEST_F(EmbeddingIo, CsvBadFirstRowIsAnErrorNotAHeader) {
    // Only a line of names is a header; a first data row with a bad number was silently dropped.
    const fs::path p = path("first.csv");
    writeFile(p, "1e400,2\n3,4\n5,6\n");
    expectInputError([&] { readEmbedding(p, 2); }, p, "line 1, column 1");
    writeFile(p, "x,y\n3,4\n5,6\n");
    EXPECT_EQ(readEmbedding(p, 2).size(), 2);
}

TEST_F(EmbeddingIo, CsvWrongColumnCountNamesTheLine) {
    writeFile(path("cols.csv"), "1,2\n3,4,5\n");
    expectInputError([&] { readEmbedding(path("cols.csv")); }, path("cols.csv"), "line 2");
    writeFile(path("one.csv"), "1,2\n3\n");
    expectInputError([&] { readEmbedding(path("one.csv")); }, path("one.csv"), "line 2");
    writeFile(path("hdr.csv"), "x,y\na,b\n");
    expectInputError([&] { readEmbedding(path("hdr.csv")); }, path("hdr.csv"), "line 2, column 1");
}

TEST_F(EmbeddingIo, CsvNaNInfAndOutOfRangeNameTheLine) {
    writeFile(path("nan.csv"), "1,2\nnan,4\n");
    expectInputError([&] { readEmbedding(path("nan.csv")); }, path("nan.csv"), "line 2, column 1");
    writeFile(path("inf.csv"), "1,2\n3,-inf\n");
    expectInputError([&] { readEmbedding(path("inf.csv")); }, path("inf.csv"), "line 2, column 2");
    writeFile(path("big.csv"), "1,2\n3,1e39\n");
    expectInputError([&] { readEmbedding(path("big.csv")); }, path("big.csv"), "line 2, column 2");
    writeFile(path("empty.csv"), "x,y\n");
    expectInputError([&] { readEmbedding(path("empty.csv")); }, path("empty.csv"), "positions");
}

TEST_F(EmbeddingIo, BinaryNaNAndInfNameTheFile) {
    writeFile(path("nan.f32"), bytesOf(std::vector<float>{1, std::numeric_limits<float>::quiet_NaN()}));
    auto e = expectInputError([&] { readEmbedding(path("nan.f32")); }, path("nan.f32"), "y");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "NaN"));
    writeFile(path("inf.npy"), npyBytes("<f4", "(1, 2)", bytesOf(std::vector<float>{std::numeric_limits<float>::infinity(), 0})));
    e = expectInputError([&] { readEmbedding(path("inf.npy")); }, path("inf.npy"), "x");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "Inf"));
}

TEST_F(EmbeddingIo, F32LengthMustBeAMultipleOfEight) {
    writeFile(path("odd.f32"), std::string(12, '\0'));
    const auto e = expectInputError([&] { readEmbedding(path("odd.f32")); }, path("odd.f32"), "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "12 bytes"));
    writeFile(path("zero.f32"), "");
    expectInputError([&] { readEmbedding(path("zero.f32")); }, path("zero.f32"), "positions");
}

TEST_F(EmbeddingIo, UnknownExtensionAndMissingFile) {
    expectInputError([&] { readEmbedding(path("e.txt")); }, path("e.txt"), "extension");
    expectInputError([&] { writeEmbedding(sampleEmbedding(), path("e.txt")); }, path("e.txt"), "extension");
    expectInputError([&] { readEmbedding(path("missing.npy")); }, path("missing.npy"), "file");
    EXPECT_TRUE(entries().empty());
}

} // namespace
} // namespace mvr::io::test
