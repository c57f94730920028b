#include "IoTestUtil.h"

#include "core/io/Npy.h"

#include <cmath>

namespace mvr::io::test {
namespace {

// A .npy file with an arbitrary header dict, padded the way NumPy pads it.
std::string npyBytes(const std::string& dict, const std::string& data, int major = 1) {
    std::string h = dict;
    const std::size_t lenField = major == 1 ? 2 : 4;
    while ((10 + lenField - 2 + h.size() + 1) % 64) h += ' ';
    h += '\n';
    std::string out = "\x93NUMPY";
    out += char(major);
    out += char(0);
    for (std::size_t i = 0; i < lenField; ++i) out += char((h.size() >> (8 * i)) & 0xff);
    return out + h + data;
}

class NpyIo : public IoTest {};

TEST_F(NpyIo, Float32RoundTripIsExact) {
    const std::vector<float> v = {0.1f, -2.5f, 3e-38f, 1e38f, 0.f, -0.f};
    const fs::path p = path("a.npy");
    writeNpyFloat32(p, v.data(), {3, 2});
    EXPECT_EQ(fs::file_size(p) % 64, v.size() * 4 % 64); // header padded to 64 bytes
    const NpyArray a = readNpy(p);
    EXPECT_EQ(a.kind, 'f');
    EXPECT_EQ(a.itemSize, 4);
    EXPECT_EQ(a.shape, (std::vector<std::int64_t>{3, 2}));
    ASSERT_EQ(a.count(), 6);
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(float(a.value(std::int64_t(i))), v[i]);
    EXPECT_TRUE(std::signbit(a.value(5)));
}

TEST_F(NpyIo, Uint8RoundTripAndScalarAndEmptyShapes) {
    const std::vector<std::uint8_t> v = {0, 1, 255};
    writeNpyUint8(path("u.npy"), v.data(), {3});
    const NpyArray a = readNpy(path("u.npy"));
    EXPECT_EQ(a.kind, 'u');
    EXPECT_EQ(a.shape, (std::vector<std::int64_t>{3}));
    EXPECT_EQ(a.value(2), 255.0);
    writeNpyFloat32(path("empty.npy"), nullptr, {0, 2});
    EXPECT_EQ(readNpy(path("empty.npy")).count(), 0);
    const float one = 1.5f;
    writeNpyFloat32(path("scalar.npy"), &one, {});
    const NpyArray s = readNpy(path("scalar.npy"));
    EXPECT_TRUE(s.shape.empty());
    EXPECT_EQ(s.value(0), 1.5);
}

TEST_F(NpyIo, ReadsEveryKindSizeAndByteOrder) {
    struct Case {
        std::string descr, data;
        std::vector<double> want;
    };
    const std::vector<Case> cases = {
        {"<f4", bytesOf(std::vector<float>{1.5f, -2.f}), {1.5, -2}},
        {">f4", bytesOf(std::vector<float>{1.5f, -2.f}, true), {1.5, -2}},
        {"<f8", bytesOf(std::vector<double>{0.1, -1e300}), {0.1, -1e300}},
        {">f8", bytesOf(std::vector<double>{0.1, -1e300}, true), {0.1, -1e300}},
        {"<f2", bytesOf(std::vector<std::uint16_t>{0x3e00, 0xc000}), {1.5, -2}},
        {"|u1", bytesOf(std::vector<std::uint8_t>{0, 255}), {0, 255}},
        {"|i1", bytesOf(std::vector<std::int8_t>{-128, 127}), {-128, 127}},
        {"|b1", bytesOf(std::vector<std::uint8_t>{0, 1}), {0, 1}},
        {"<u2", bytesOf(std::vector<std::uint16_t>{1, 65535}), {1, 65535}},
        {">u2", bytesOf(std::vector<std::uint16_t>{1, 65535}, true), {1, 65535}},
        {"<i2", bytesOf(std::vector<std::int16_t>{-3, 300}), {-3, 300}},
        {"<i4", bytesOf(std::vector<std::int32_t>{-70000, 5}), {-70000, 5}},
        {">i4", bytesOf(std::vector<std::int32_t>{-70000, 5}, true), {-70000, 5}},
        {"<u4", bytesOf(std::vector<std::uint32_t>{4000000000u, 5}), {4000000000.0, 5}},
        {"<i8", bytesOf(std::vector<std::int64_t>{-(std::int64_t(1) << 40), 7}), {-1099511627776.0, 7}},
        {">u8", bytesOf(std::vector<std::uint64_t>{std::uint64_t(1) << 63, 7}, true), {9223372036854775808.0, 7}},
    };
    for (int major : {1, 2, 3}) {
        for (const auto& c : cases) {
            SCOPED_TRACE(c.descr + " v" + std::to_string(major));
            const fs::path p = path("k.npy");
            writeFile(p, npyBytes("{'descr': '" + c.descr + "', 'fortran_order': False, 'shape': (2,), }", c.data, major));
            const NpyArray a = readNpy(p);
            ASSERT_EQ(a.count(), 2);
            for (std::int64_t i = 0; i < 2; ++i) EXPECT_EQ(a.value(i), c.want[std::size_t(i)]);
        }
    }
}

TEST_F(NpyIo, HeaderDictMayUseOtherOrderAndDoubleQuotes) {
    const fs::path p = path("o.npy");
    writeFile(p, npyBytes("{\"shape\": (1, 2), \"fortran_order\": False, \"descr\": \"<f4\"}", bytesOf(std::vector<float>{1, 2})));
    EXPECT_EQ(readNpy(p).shape, (std::vector<std::int64_t>{1, 2}));
}

TEST_F(NpyIo, BadMagicIsNamed) {
    const fs::path p = path("m.npy");
    std::string b = npyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (1,), }", std::string(4, '\0'));
    b[1] = 'X';
    writeFile(p, b);
    expectInputError([&] { readNpy(p); }, p, "magic");
}

TEST_F(NpyIo, TruncatedHeaderIsNamed) {
    const std::string full = npyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (1,), }", std::string(4, '\0'));
    writeFile(path("h.npy"), full.substr(0, 40));
    expectInputError([&] { readNpy(path("h.npy")); }, path("h.npy"), "header");
    writeFile(path("h2.npy"), full.substr(0, 9));
    expectInputError([&] { readNpy(path("h2.npy")); }, path("h2.npy"), "file length");
    writeFile(path("h3.npy"), std::string("\x93NUMPY\x02\x00\x10\x00\x00", 11));
    expectInputError([&] { readNpy(path("h3.npy")); }, path("h3.npy"), "header length");
}

TEST_F(NpyIo, FortranOrderIsRejected) {
    const fs::path p = path("f.npy");
    writeFile(p, npyBytes("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 2), }", std::string(16, '\0')));
    const auto e = expectInputError([&] { readNpy(p); }, p, "fortran_order");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "True"));
}

TEST_F(NpyIo, DataLengthMustMatchShape) {
    const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
    writeFile(path("short.npy"), npyBytes(dict, std::string(23, '\0')));
    const auto e = expectInputError([&] { readNpy(path("short.npy")); }, path("short.npy"), "file length");
    writeFile(path("long.npy"), npyBytes(dict, std::string(25, '\0')));
    expectInputError([&] { readNpy(path("long.npy")); }, path("long.npy"), "file length");
}

TEST_F(NpyIo, AbsurdShapesAreRejectedBeforeAllocating) {
    auto bad = [&](const std::string& shape, const std::string& field) {
        SCOPED_TRACE(shape);
        const fs::path p = path("s.npy");
        writeFile(p, npyBytes("{'descr': '<f8', 'fortran_order': False, 'shape': " + shape + ", }", std::string(8, '\0')));
        expectInputError([&] { readNpy(p); }, p, field);
    };
    bad("(1000000000000, 1000000000000)", "shape");       // 10^24 elements overflows int64
    bad("(1000000000000, 2)", "file length");             // fits int64 but not the file
    bad("(4611686018427387904, 4)", "shape");            // 2^62·4 overflows int64
    bad("(1152921504606846976, 1)", "shape");            // count fits, count·8 bytes overflows
    bad("(99999999999999999999,)", "header");            // beyond int64 in the text itself
    bad("(-1, 2)", "header");
}

TEST_F(NpyIo, MalformedHeadersAreNamed) {
    auto bad = [&](const std::string& dict, const std::string& field) {
        SCOPED_TRACE(dict);
        const fs::path p = path("d.npy");
        writeFile(p, npyBytes(dict, std::string(8, '\0')));
        expectInputError([&] { readNpy(p); }, p, field);
    };
    bad("{'descr': '<f4', 'fortran_order': False, 'shape': (2,) ", "header");       // unclosed dict
    bad("{'descr': '<f4' 'fortran_order': False, 'shape': (2,)}", "header");        // missing comma
    bad("{'descr': '<f4', 'fortran_order': Nope, 'shape': (2,)}", "header");
    bad("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), 'x': 1}", "header"); // value type
    bad("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), 'x': 'y'}", "x");   // unknown key
    bad("{'descr': '<f4', 'shape': (2,)}", "fortran_order");
    bad("{'descr': '<c8', 'fortran_order': False, 'shape': (1,)}", "descr");
    bad("{'descr': '<U4', 'fortran_order': False, 'shape': (2,)}", "descr");
    bad("{'descr': '|f4', 'fortran_order': False, 'shape': (2,)}", "descr");
    bad("{'descr': '<f16', 'fortran_order': False, 'shape': (2,)}", "descr");
    bad("{'descr': (2,), 'fortran_order': False, 'shape': (2,)}", "descr");
    bad("{'descr': '<f4', 'fortran_order': False, 'shape': 'x'}", "shape");
    bad("{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, 'shape': (2,)}", "header");
}

TEST_F(NpyIo, UnsupportedVersionIsNamed) {
    std::string b = npyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': (1,), }", std::string(4, '\0'));
    b[6] = 4;
    writeFile(path("v.npy"), b);
    expectInputError([&] { readNpy(path("v.npy")); }, path("v.npy"), "version");
}

} // namespace
} // namespace mvr::io::test
