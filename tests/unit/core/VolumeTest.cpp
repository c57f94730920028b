#include "core/Error.h"
#include "core/Volume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mvr;

TEST(Volume, IndexingIsXFastestAndInterleaved) {
    std::vector<float> v(2 * 3 * 4 * 2);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i);
    Volume vol({2, 3, 4}, 2, v, "t");
    EXPECT_EQ(vol.voxelCount(), 24);
    EXPECT_EQ(vol.index(1, 0, 0), 1);
    EXPECT_EQ(vol.index(0, 1, 0), 2);
    EXPECT_EQ(vol.index(0, 0, 1), 6);
    EXPECT_EQ(vol.at(1, 2, 3, 1), float((1 + 2 * 2 + 3 * 6) * 2 + 1));
    EXPECT_EQ(vol.range(0).min, 0.f);
    EXPECT_EQ(vol.range(1).max, float(v.size() - 1));
}

TEST(Volume, RangeUsesTrueMinimumForNegativeData) {
    // The reference initialised maxima with FLT_MIN (docs/decisions.md D6, D24): an all-negative channel broke.
    Volume vol({2, 1, 1}, 1, {-5.f, -3.f});
    EXPECT_EQ(vol.range(0).min, -5.f);
    EXPECT_EQ(vol.range(0).max, -3.f);
}

TEST(Volume, RejectsWrongValueCount) {
    try {
        Volume({2, 2, 2}, 3, std::vector<float>(23), "vol.raw");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "vol.raw");
        EXPECT_EQ(e.field(), "values");
        EXPECT_NE(std::string(e.what()).find("24"), std::string::npos);
    }
}

TEST(Volume, RejectsNaNAndInfNamingTheVoxel) {
    std::vector<float> v(8, 1.f);
    v[5] = std::numeric_limits<float>::quiet_NaN();
    try {
        Volume({2, 2, 2}, 1, v, "x.nrrd");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("NaN at voxel (1,0,1)"), std::string::npos) << e.what();
    }
    v[5] = std::numeric_limits<float>::infinity();
    EXPECT_THROW(Volume({2, 2, 2}, 1, v), InputError);
}

TEST(Volume, AbsurdSizesAreErrorsNotAllocations) {
    EXPECT_THROW(Volume::checkedValueCount({0, 1, 1}, 1, "f"), InputError);
    EXPECT_THROW(Volume::checkedValueCount({1 << 20, 1, 1}, 1, "f"), InputError);
    EXPECT_THROW(Volume::checkedValueCount({1, 1, 1}, 0, "f"), InputError);
    EXPECT_THROW(Volume::checkedValueCount({1, 1, 1}, 100000, "f"), InputError);
    // 32768³ × 4096 overflows any 32-bit count and exceeds the value limit.
    EXPECT_THROW(Volume::checkedValueCount({32768, 32768, 32768}, 4096, "f"), InputError);
    EXPECT_EQ(Volume::checkedValueCount({512, 512, 512}, 4, "f"), std::int64_t(512) * 512 * 512 * 4);
}

TEST(Volume, MaskMustMatchVoxelCount) {
    Volume vol({2, 2, 1}, 1, {1, 2, 3, 4});
    EXPECT_THROW(vol.setMask({1, 0, 1}, "m.npy"), InputError);
    const Revision before = vol.revision();
    vol.setMask({0, 5, 0, 1});
    EXPECT_TRUE(vol.masked(1));
    EXPECT_FALSE(vol.masked(0));
    EXPECT_EQ(vol.maskedCount(), 2);
    EXPECT_NE(vol.revision(), before);
}

TEST(Volume, MetadataValidation) {
    Volume vol({1, 1, 1}, 2, {1, 2});
    EXPECT_THROW(vol.setSpacing({1, 0, 1}), InputError);
    EXPECT_THROW(vol.setSpacing({1, std::nan(""), 1}), InputError);
    EXPECT_THROW(vol.setDimensionNames({"a"}), InputError);
    vol.setDimensionNames({"a", ""});
    EXPECT_EQ(vol.dimensionName(0), "a");
    EXPECT_EQ(vol.dimensionName(1), "dim1");
}

TEST(Volume, UnmaskedRangeLeavesOutMaskedVoxels) {
    // 4 voxels × 2 values; voxel 3 masked holds the extremes of both channels.
    Volume v({4, 1, 1}, 2, {1.f, -1.f, 2.f, -2.f, 3.f, -3.f, 100.f, -100.f});
    EXPECT_EQ(v.unmaskedRange(0).max, 100.f); // no mask: the whole range
    v.setMask({0, 0, 0, 1});
    EXPECT_EQ(v.range(0).max, 100.f);
    EXPECT_EQ(v.unmaskedRange(0).min, 1.f);
    EXPECT_EQ(v.unmaskedRange(0).max, 3.f);
    EXPECT_EQ(v.unmaskedRange(1).min, -3.f);
    EXPECT_EQ(v.unmaskedRange(1).max, -1.f);
    v.setMask({1, 1, 1, 1}); // nothing shows: the whole range, never an empty one
    EXPECT_EQ(v.unmaskedRange(0).min, 1.f);
    EXPECT_EQ(v.unmaskedRange(0).max, 100.f);
    v.setMask({});
    EXPECT_EQ(v.unmaskedRange(1).min, -100.f);
}
