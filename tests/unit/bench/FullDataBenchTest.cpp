// The `mvr bench-full` library on a tiny phantom: one row per configuration with the median of
// its timing rounds, the CSV's columns, where each row's neighbour index came from and its build
// time (built / shared / disk: the "build s" of graph rows was 0.0 before, the field's column),
// the speed-up against the reference row of the same run, and bad options refused before
// anything is measured.
#include "CsvTestUtil.h"

#include "bench/FullDataBench.h"
#include "core/Error.h"
#include "core/Phantom.h"
#include "pipeline/SearchResources.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <unistd.h>

using namespace mvr;

namespace {

Scene tinyPhantom() {
    PhantomParams p;
    p.size = 10;
    p.dims = 4;
    return makePhantomScene(makePhantom(p));
}

std::filesystem::path tempDir(const std::string& name) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("mvr-bench-full-test-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

bench::FullDataBenchOptions options(const std::filesystem::path& out) {
    bench::FullDataBenchOptions o;
    o.size = {16, 16};
    o.rays = 20;
    o.repeat = 3;
    o.threads = 1;
    // Two graph rows on one index (they differ in ef only), one on another (M 8, efC 100), and
    // the reference preset.
    o.configs = {"reference", "S ef8", "S ef16", "S M8 efC100 ef16"};
    o.out = out;
    return o;
}

std::string errorOf(const Scene& scene, const bench::FullDataBenchOptions& o) {
    int lines = 0;
    bench::FullDataBench::Progress p;
    p.log = [&](const std::string&) { ++lines; };
    try {
        bench::FullDataBench lab(scene, o, p);
    } catch (const InputError& e) {
        EXPECT_EQ(lines, 0) << "measured before refusing";
        return e.what();
    }
    return "<accepted>";
}

} // namespace

TEST(FullDataBench, BadOptionsAreRefusedNamingTheOptionBeforeAnythingRuns) {
    const Scene scene = tinyPhantom();
    const auto dir = tempDir("bad");
    bench::FullDataBenchOptions o = options(dir);
    EXPECT_EQ(errorOf(scene, o), "<accepted>");
    o.configs = {"default", "bogus"};
    EXPECT_NE(errorOf(scene, o).find("--configs"), std::string::npos);
    o = options(dir);
    o.frameConfigs = {"bogus"};
    EXPECT_NE(errorOf(scene, o).find("--frame-configs"), std::string::npos);
    o.frameConfigs = {"S field s2"}; // a field row has no whole-view run
    EXPECT_NE(errorOf(scene, o).find("--frame-configs"), std::string::npos);
    o = options(dir);
    o.repeat = 0;
    EXPECT_NE(errorOf(scene, o).find("--repeat"), std::string::npos);
    o = options(dir);
    o.rays = -1;
    EXPECT_NE(errorOf(scene, o).find("--rays"), std::string::npos);
    o = options(dir);
    o.size = {0, 16};
    EXPECT_NE(errorOf(scene, o).find("--size"), std::string::npos);
    o = options(dir);
    o.grid = (dir / "none.json").string();
    EXPECT_NE(errorOf(scene, o).find("none.json"), std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST(FullDataBench, RowsTheirMedianTheIndexBuildAndWhereEachIndexCameFrom) {
    const Scene scene = tinyPhantom();
    const auto dir = tempDir("rows");
    const bench::FullDataBenchOptions o = options(dir);
    std::vector<bench::FullDataBenchRow> rows;
    {
        bench::FullDataBench lab(scene, o);
        ASSERT_EQ(lab.configs().size(), 4u);
        rows = lab.measureConfigs();
        bench::writeFullDataCsv(rows, lab.run(), dir / "bench_full.csv");
        EXPECT_EQ(lab.run().raysMeasured, 20u);
    }
    ASSERT_EQ(rows.size(), 4u);
    for (const bench::FullDataBenchRow& r : rows) {
        ASSERT_EQ(r.times.size(), 3u) << r.c.name;
        std::vector<double> t = r.times;
        std::sort(t.begin(), t.end());
        EXPECT_DOUBLE_EQ(r.seconds, t[1]) << r.c.name;
    }
    EXPECT_EQ(rows[1].c.name, "S ef8");
    // The first graph row built its index (and says how long that took); the next one with the
    // same build parameters shares it (same build time); the M 8 row built another.
    EXPECT_EQ(rows[1].index, "built");
    EXPECT_GT(rows[1].indexBuildSeconds, 0.0);
    EXPECT_EQ(rows[2].index, "shared");
    EXPECT_EQ(rows[2].indexBuildSeconds, rows[1].indexBuildSeconds);
    EXPECT_EQ(rows[3].index, "built");
    EXPECT_GT(rows[3].indexBuildSeconds, 0.0);
    const std::string table = bench::formatFullDataTable(rows);
    EXPECT_NE(table.find("built"), std::string::npos) << table;

    const test::CsvTable t = test::readCsv(dir / "bench_full.csv");
    ASSERT_EQ(t.rows.size(), 4u);
    for (const char* col : {"config", "seconds_per_frame", "speedup_vs_reference", "field_build_s", "region_error",
                            "index", "index_build_s", "index_load_s"})
        EXPECT_NE(std::find(t.header.begin(), t.header.end(), col), t.header.end()) << col;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
        EXPECT_EQ(t.fieldCounts[i], t.header.size());
        EXPECT_EQ(t.rows[i].at("config"), rows[i].c.name);
        EXPECT_EQ(t.rows[i].at("index"), rows[i].index);
    }
    EXPECT_GT(std::stod(t.rows[1].at("index_build_s")), 0.0);
    EXPECT_EQ(t.rows[1].at("index_load_s"), "");

    // A second run with the same folder finds the graph indexes in its cache: "disk", a load
    // time and no build time.
    bench::FullDataBenchOptions again = o;
    again.configs = {"S ef8"};
    pipeline::IndexProvider::shared().clear(); // not this process's memory: the cache folder
    bench::FullDataBench lab2(scene, again);
    const std::vector<bench::FullDataBenchRow> rows2 = lab2.measureConfigs();
    ASSERT_EQ(rows2.size(), 1u);
    EXPECT_EQ(rows2[0].index, "disk");
    EXPECT_EQ(rows2[0].indexBuildSeconds, 0.0);
    EXPECT_GT(rows2[0].indexLoadSeconds, 0.0);
    std::filesystem::remove_all(dir);
}

// speedup_vs_reference = the reference row's frame time / the row's, of the rows written together.
TEST(FullDataBenchCsv, TheSpeedUpIsAgainstTheReferenceRowOfTheSameRun) {
    const auto dir = tempDir("csv");
    std::vector<bench::FullDataBenchRow> rows(3);
    rows[0].c.name = "default";
    rows[0].frameSeconds = 0.5;
    rows[1].c.name = "reference";
    rows[1].frameSeconds = 4.0;
    rows[2].c.name = "other";
    rows[2].frameSeconds = 2.0;
    for (auto& r : rows) r.index = "built";
    bench::writeFullDataCsv(rows, {}, dir / "bench_full.csv");
    const test::CsvTable t = test::readCsv(dir / "bench_full.csv");
    ASSERT_EQ(t.rows.size(), 3u);
    EXPECT_DOUBLE_EQ(std::stod(t.rows[0].at("speedup_vs_reference")), 8.0);
    EXPECT_DOUBLE_EQ(std::stod(t.rows[1].at("speedup_vs_reference")), 1.0);
    EXPECT_DOUBLE_EQ(std::stod(t.rows[2].at("speedup_vs_reference")), 2.0);
    // Without a reference row the column stays empty rather than holding a ratio to something else.
    rows.erase(rows.begin() + 1);
    bench::writeFullDataCsv(rows, {}, dir / "bench_full.csv");
    EXPECT_EQ(test::readCsv(dir / "bench_full.csv").rows[0].at("speedup_vs_reference"), "");
    std::filesystem::remove_all(dir);
}

// With serial builds the index is built before the row's pipeline asks for it (which then finds it
// in memory): the row still reports that build, from the index's own record.
TEST(FullDataBench, ASerialBuildIsReportedAsTheRowsBuild) {
    const Scene scene = tinyPhantom();
    const auto dir = tempDir("serial");
    bench::FullDataBenchOptions o = options(dir);
    o.configs = {"S ef8"};
    o.repeat = 1;
    o.serialBuilds = true;
    pipeline::IndexProvider::shared().clear();
    bench::FullDataBench lab(scene, o);
    const std::vector<bench::FullDataBenchRow> rows = lab.measureConfigs();
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].index, "built");
    EXPECT_GT(rows[0].indexBuildSeconds, 0.0);
    EXPECT_TRUE(std::filesystem::is_directory(dir / "index-cache-serial"));
    std::filesystem::remove_all(dir);
}
