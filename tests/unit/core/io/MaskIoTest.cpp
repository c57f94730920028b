#include "IoTestUtil.h"

#include "core/io/Npy.h"
#include "core/io/VolumeIO.h"

#include <cmath>

namespace mvr::io::test {
namespace {

class MaskIo : public IoTest {};

TEST_F(MaskIo, NpyRoundTripUsesZyxShape) {
    const VolumeSize size{4, 3, 2};
    std::vector<std::uint8_t> mask(24);
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = (i % 3 == 0) ? 1 : 0;
    mask[5] = 7; // any nonzero is "masked"
    writeMaskNpy(mask, size, path("m.npy"));
    const NpyArray a = readNpy(path("m.npy"));
    EXPECT_EQ(a.shape, (std::vector<std::int64_t>{2, 3, 4}));
    const auto r = readMask(path("m.npy"), size);
    ASSERT_EQ(r.size(), mask.size());
    for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i], mask[i] ? 1 : 0) << i;
}

TEST_F(MaskIo, FlatBoolAndFloatNpyMasksAreAccepted) {
    const VolumeSize size{2, 2, 1};
    std::vector<float> f = {0.f, 0.5f, -1.f, 0.f};
    writeNpyFloat32(path("f.npy"), f.data(), {4});
    EXPECT_EQ(readMask(path("f.npy"), size), (std::vector<std::uint8_t>{0, 1, 1, 0}));
}

TEST_F(MaskIo, BoolNpyMaskAndNaNRejection) {
    std::string h = "{'descr': '|b1', 'fortran_order': False, 'shape': (1, 1, 3), }";
    while ((10 + h.size() + 1) % 64) h += ' ';
    h += '\n';
    std::string b = "\x93NUMPY\x01";
    b += '\0';
    b += char(h.size());
    b += '\0';
    writeFile(path("b.npy"), b + h + std::string("\x00\x01\x01", 3));
    EXPECT_EQ(readMask(path("b.npy"), {3, 1, 1}), (std::vector<std::uint8_t>{0, 1, 1}));
    const std::vector<float> f = {0.f, std::nanf("")};
    writeNpyFloat32(path("nan.npy"), f.data(), {2});
    expectInputError([&] { readMask(path("nan.npy"), {2, 1, 1}); }, path("nan.npy"), "mask");
}

TEST_F(MaskIo, WrongSizeIsNamed) {
    std::vector<std::uint8_t> mask(24, 1);
    writeMaskNpy(mask, {4, 3, 2}, path("m.npy"));
    auto e = expectInputError([&] { readMask(path("m.npy"), {4, 3, 3}); }, path("m.npy"), "shape");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "(2, 3, 4)")) << e->what();
    // Same voxel count, transposed shape: also wrong.
    expectInputError([&] { readMask(path("m.npy"), {2, 3, 4}); }, path("m.npy"), "shape");
    expectInputError([&] { writeMaskNpy(std::vector<std::uint8_t>(5), {4, 3, 2}, path("w.npy")); }, path("w.npy"), "mask");
    EXPECT_FALSE(fs::exists(path("w.npy")));
}

TEST_F(MaskIo, VolumeFileMasks) {
    std::vector<float> values = {0, 1, 0, 2, 0, 0, 3, 0};
    const Volume v({2, 2, 2}, 1, values, "mask");
    writeVolume(v, path("m.nrrd"));
    EXPECT_EQ(readMask(path("m.nrrd"), {2, 2, 2}), (std::vector<std::uint8_t>{0, 1, 0, 1, 0, 0, 1, 0}));
    expectInputError([&] { readMask(path("m.nrrd"), {2, 2, 3}); }, path("m.nrrd"), "size");
    writeVolume(sampleVolume({2, 2, 2}, 2), path("m2.nii"));
    expectInputError([&] { readMask(path("m2.nii"), {2, 2, 2}); }, path("m2.nii"), "dims");
}

} // namespace
} // namespace mvr::io::test
