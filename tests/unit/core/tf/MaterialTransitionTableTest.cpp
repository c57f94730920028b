#include "core/MaterialTransitionTable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace mvr {
namespace {

// A colour that names its cell, so a moved cell can be traced to where it came from.
Rgba tag(int from, int to) { return {float(from) / 10.f, float(to) / 10.f, 0.25f, 1.f}; }

TEST(MaterialTable, StartsAsAirOnlyWithTheDefaultCell) {
    const MaterialTransitionTable t;
    EXPECT_EQ(t.materials(), 0);
    EXPECT_EQ(t.order(), 1);
    EXPECT_EQ(t.at(0, 0), MaterialTransitionTable::kDefaultCell);
    EXPECT_FLOAT_EQ(MaterialTransitionTable::kDefaultCell.r, 50.f / 255.f);
    EXPECT_EQ(MaterialTransitionTable::kDefaultCell.a, 0.f);
}

TEST(MaterialTable, SizedConstructorFillsDefaults) {
    const MaterialTransitionTable t(3);
    EXPECT_EQ(t.order(), 4);
    for (int f = 0; f < 4; ++f)
        for (int to = 0; to < 4; ++to) EXPECT_EQ(t.at(f, to), MaterialTransitionTable::kDefaultCell);
    EXPECT_THROW(MaterialTransitionTable(-1), std::invalid_argument);
    EXPECT_THROW(MaterialTransitionTable(256), std::invalid_argument);
    EXPECT_NO_THROW(MaterialTransitionTable(255));
}

TEST(MaterialTable, SetAndAtAreDirectional) {
    MaterialTransitionTable t(2);
    t.set(1, 2, tag(1, 2));
    EXPECT_EQ(t.at(1, 2), tag(1, 2));
    EXPECT_EQ(t.at(2, 1), MaterialTransitionTable::kDefaultCell); // a→b is not b→a
}

TEST(MaterialTable, BoundsAreChecked) {
    MaterialTransitionTable t(2);
    EXPECT_THROW((void)t.at(3, 0), std::out_of_range);
    EXPECT_THROW((void)t.at(0, 3), std::out_of_range);
    EXPECT_THROW((void)t.at(-1, 0), std::out_of_range);
    EXPECT_THROW(t.set(0, -1, tag(0, 0)), std::out_of_range);
    EXPECT_THROW(t.set(3, 3, tag(0, 0)), std::out_of_range);
}

TEST(MaterialTable, RejectsInvalidColours) {
    MaterialTransitionTable t(1);
    const MaterialTransitionTable before = t;
    EXPECT_THROW(t.set(1, 1, {1.5f, 0.f, 0.f, 0.f}), std::invalid_argument);
    EXPECT_THROW(t.set(1, 1, {0.f, -0.1f, 0.f, 0.f}), std::invalid_argument);
    EXPECT_THROW(t.set(1, 1, {0.f, 0.f, std::nanf(""), 0.f}), std::invalid_argument);
    EXPECT_THROW(t.set(1, 1, {0.f, 0.f, 0.f, INFINITY}), std::invalid_argument);
    EXPECT_EQ(t, before);
    EXPECT_NO_THROW(t.set(1, 1, {0.f, 1.f, 0.f, 1.f})); // the range is closed
}

TEST(MaterialTable, AddMaterialKeepsCellsAtTheirIndices) {
    MaterialTransitionTable t(1);
    t.set(0, 1, tag(0, 1));
    t.set(1, 0, tag(1, 0));
    t.set(1, 1, tag(1, 1));
    t.addMaterial();
    ASSERT_EQ(t.order(), 3);
    EXPECT_EQ(t.at(0, 1), tag(0, 1));
    EXPECT_EQ(t.at(1, 0), tag(1, 0));
    EXPECT_EQ(t.at(1, 1), tag(1, 1));
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(t.at(2, i), MaterialTransitionTable::kDefaultCell);
        EXPECT_EQ(t.at(i, 2), MaterialTransitionTable::kDefaultCell);
    }
}

// docs/decisions.md D5: the reference only dropped the last row, so after deleting material 2 the cells
// of material 3 stayed at index 3 (now out of the table) and column 2 kept material 2's cells.
TEST(MaterialTable, RemoveDeletesRowAndColumnAndShiftsLaterIds) {
    MaterialTransitionTable t(3);
    for (int f = 0; f < 4; ++f)
        for (int to = 0; to < 4; ++to) t.set(f, to, tag(f, to));
    t.removeMaterial(2);
    ASSERT_EQ(t.materials(), 2);
    ASSERT_EQ(t.order(), 3);
    EXPECT_EQ(t.at(1, 2), tag(1, 3));
    EXPECT_EQ(t.at(2, 1), tag(3, 1));
    EXPECT_EQ(t.at(2, 2), tag(3, 3));
    EXPECT_EQ(t.at(0, 2), tag(0, 3));
    EXPECT_EQ(t.at(2, 0), tag(3, 0));
    EXPECT_EQ(t.at(1, 1), tag(1, 1));
    EXPECT_EQ(t.at(0, 0), tag(0, 0));
    // Nothing of material 2's row or column survives anywhere.
    for (int f = 0; f < 3; ++f)
        for (int to = 0; to < 3; ++to) {
            EXPECT_NE(t.at(f, to).r, 0.2f) << f << "," << to;
            EXPECT_NE(t.at(f, to).g, 0.2f) << f << "," << to;
        }
}

TEST(MaterialTable, RemoveFirstAndLast) {
    MaterialTransitionTable t(3);
    for (int f = 0; f < 4; ++f)
        for (int to = 0; to < 4; ++to) t.set(f, to, tag(f, to));
    MaterialTransitionTable first = t;
    first.removeMaterial(1);
    EXPECT_EQ(first.at(1, 2), tag(2, 3));
    EXPECT_EQ(first.at(2, 1), tag(3, 2));
    EXPECT_EQ(first.at(0, 1), tag(0, 2));
    MaterialTransitionTable last = t;
    last.removeMaterial(3);
    for (int f = 0; f < 3; ++f)
        for (int to = 0; to < 3; ++to) EXPECT_EQ(last.at(f, to), tag(f, to));
}

TEST(MaterialTable, RemoveRejectsAirAndUnknownIds) {
    MaterialTransitionTable t(2);
    EXPECT_THROW(t.removeMaterial(0), std::out_of_range);
    EXPECT_THROW(t.removeMaterial(3), std::out_of_range);
    EXPECT_EQ(t.order(), 3);
}

TEST(MaterialTable, Accepts255MaterialsAndRejectsThe256th) {
    MaterialTransitionTable t;
    for (int i = 0; i < 255; ++i) t.addMaterial();
    EXPECT_EQ(t.materials(), 255);
    EXPECT_EQ(t.order(), 256);
    t.set(255, 255, tag(2, 5));
    EXPECT_EQ(t.at(255, 255), tag(2, 5));
    EXPECT_THROW(t.addMaterial(), std::length_error);
    EXPECT_EQ(t.materials(), 255);
}

TEST(TransitionTable, EqualityComparesCells) {
    MaterialTransitionTable a(2), b(2);
    EXPECT_EQ(a, b);
    b.set(2, 1, tag(2, 1));
    EXPECT_NE(a, b);
    EXPECT_NE(MaterialTransitionTable(1), MaterialTransitionTable(2));
}

} // namespace
} // namespace mvr
