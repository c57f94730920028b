// bench::runIndexScaling (`mvr bench-index`): one row per phantom and round with the index's point
// count as the dedup gives it (checked against VoxelIndexSource on the same phantom), the
// subsample's count where one is asked for, bytes and times > 0; the CSV has a line per row; bad
// options are refused before anything runs. Times are never asserted beyond being measured.
#include "ann/IndexSubsample.h"
#include "ann/VoxelIndexSource.h"
#include "bench/IndexScaling.h"
#include "core/Error.h"
#include "core/Phantom.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace mvr::bench {
namespace {

IndexScalingOptions small() {
    IndexScalingOptions o;
    o.sides = {10, 14};
    o.dims = {4};
    o.repeat = 2;
    o.params = FullDataParams::defaults();
    o.params.threads = 1;
    o.params.efConstruction = 40;
    return o;
}

std::int64_t uniqueOfPhantom(int side, int dims) {
    PhantomParams p;
    p.size = side;
    p.dims = dims;
    const Phantom ph = makePhantom(p);
    return ann::VoxelIndexSource::fromVolume(ph.volume).uniqueCount();
}

TEST(IndexScaling, ARowPerPhantomAndRoundWithTheDedupsPointCount) {
    const auto rows = runIndexScaling(small());
    ASSERT_EQ(rows.size(), 4u);
    for (const IndexScalingRow& r : rows) {
        SCOPED_TRACE(r.side);
        EXPECT_EQ(r.voxels, std::int64_t(r.side) * r.side * r.side);
        EXPECT_EQ(r.unique, uniqueOfPhantom(r.side, 4));
        EXPECT_EQ(r.points, r.unique);
        EXPECT_GT(r.buildSeconds, 0.0);
        EXPECT_GT(r.indexBytes, r.points * 4 * std::int64_t(sizeof(float)));
        EXPECT_EQ(r.subsampleSeconds, 0.0);
    }
    EXPECT_EQ(rows[0].round, 1);
    EXPECT_EQ(rows[1].round, 2);

    const std::filesystem::path csv = std::filesystem::temp_directory_path() /
                                      ("mvr-index-scaling-" + std::to_string(::getpid()) + ".csv");
    writeIndexScalingCsv(rows, csv);
    std::ifstream in(csv);
    std::string header, line;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("side,dims,round,voxels,unique,points,", 0), 0u) << header;
    int lines = 0;
    while (std::getline(in, line)) ++lines;
    EXPECT_EQ(lines, 4);
    std::filesystem::remove(csv);
    const std::string table = formatIndexScalingTable(rows);
    EXPECT_NE(table.find("  10³ ×  4"), std::string::npos) << table;
    EXPECT_NE(table.find("  14³ ×  4"), std::string::npos) << table;
}

TEST(IndexScaling, ASubsampledIndexHasThePlansPoints) {
    IndexScalingOptions o = small();
    o.sides = {14};
    o.repeat = 1;
    o.params.indexSubsample = IndexSubsample::Random;
    o.params.indexSubsampleFraction = 0.3;
    const auto rows = runIndexScaling(o);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].points, ann::planSubsample(o.params, rows[0].unique).points);
    EXPECT_LT(rows[0].points, rows[0].unique);
    EXPECT_NE(rows[0].index.find("random(m="), std::string::npos) << rows[0].index;
}

TEST(IndexScaling, BadOptionsAreRefusedNamingTheOption) {
    auto refused = [](IndexScalingOptions o, const std::string& option) {
        try {
            runIndexScaling(o);
            ADD_FAILURE() << "accepted; expected a refusal naming " << option;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << e.what();
        }
    };
    IndexScalingOptions o = small();
    o.sides = {};
    refused(o, "--sides");
    o = small();
    o.sides = {1};
    refused(o, "--sides");
    o = small();
    o.dims = {0};
    refused(o, "--dims");
    o = small();
    o.repeat = 0;
    refused(o, "--repeat");
    o = small();
    o.params.M = 0;
    refused(o, "full_data.M");
}

} // namespace
} // namespace mvr::bench
