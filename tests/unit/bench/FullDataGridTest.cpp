// The benchmark grid as data: the built-in table parses, every row differs from its base exactly
// by its assignments, run settings replace the rows', and bad tables name the row and key.
#include "bench/FullDataGrid.h"
#include "core/Error.h"
#include "core/SettingsSchema.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <set>

using namespace mvr;
using nlohmann::json;

namespace {
FullDataParams runParams() {
    FullDataParams r = FullDataParams::defaults();
    r.indexCache = "/tmp/cache";
    r.threads = 3;
    r.memoryBudgetMB = 64;
    return r;
}

std::string errorOf(const json& grid) {
    try {
        bench::parseGrid(grid, "grid.json", runParams());
    } catch (const InputError& e) {
        return e.what();
    }
    return "<accepted>";
}
} // namespace

TEST(FullDataGrid, TheBuiltInGridParsesWithUniqueNamesAndThePresetsAsTheyAre) {
    const std::vector<bench::GridConfig> g = bench::builtInGrid(runParams());
    ASSERT_GT(g.size(), 50u);
    std::set<std::string> names;
    for (const bench::GridConfig& c : g) {
        EXPECT_TRUE(names.insert(c.name).second) << c.name;
        EXPECT_EQ(c.params.indexCache, "/tmp/cache") << c.name;
        EXPECT_EQ(c.params.threads, 3) << c.name;
        EXPECT_EQ(c.params.memoryBudgetMB, 64) << c.name;
    }
    auto find = [&](const std::string& n) {
        for (const bench::GridConfig& c : g)
            if (c.name == n) return c.params;
        ADD_FAILURE() << "no configuration " << n;
        return FullDataParams{};
    };
    FullDataParams ref = FullDataParams::reference(), def = FullDataParams::defaults();
    for (FullDataParams* p : {&ref, &def}) {
        p->indexCache = "/tmp/cache";
        p->threads = 3;
        p->memoryBudgetMB = 64;
    }
    EXPECT_EQ(find("reference"), ref);
    EXPECT_EQ(find("default"), def);
    FullDataParams k9 = ref;
    k9.k = 9;
    EXPECT_EQ(find("reference k9"), k9);
}

TEST(FullDataGrid, ARowIsItsBaseWithItsAssignments) {
    const json grid = json::parse(R"([
        {"name": "a", "group": "g", "from": "default", "set": {"full_data.ef": 40, "full_data.backend": "faiss-ivf"}},
        {"name": "b", "group": "g", "from": "a", "set": {"full_data.mst_filter": false}, "note": "why"}
    ])");
    const std::vector<bench::GridConfig> g = bench::parseGrid(grid, "grid.json", runParams());
    ASSERT_EQ(g.size(), 2u);
    FullDataParams a = runParams();
    a.ef = 40;
    a.backend = AnnBackend::FaissIvf;
    EXPECT_EQ(g[0].params, a);
    FullDataParams b = a;
    b.mstFilter = false;
    EXPECT_EQ(g[1].params, b);
    EXPECT_EQ(g[1].note, "why");
    EXPECT_NE(bench::listGrid(g).find("b\tg\tfrom a  full_data.mst_filter=false  # why"), std::string::npos)
        << bench::listGrid(g);
}

TEST(FullDataGrid, BadTablesNameTheRowAndTheKey) {
    EXPECT_NE(errorOf(json::object()).find("an array"), std::string::npos);
    EXPECT_NE(errorOf(json::parse(R"([{"name": "a", "group": "g", "from": "nowhere"}])")).find("[0] (a).from"),
              std::string::npos);
    EXPECT_NE(errorOf(json::parse(R"([{"name": "a", "group": "g", "from": "default", "set": {"full_data.ef": 0}}])"))
                  .find("settings.full_data.ef"),
              std::string::npos);
    EXPECT_NE(errorOf(json::parse(R"([{"name": "a", "group": "g", "from": "default", "set": {"step_size": 1}}])"))
                  .find("a full_data.* setting"),
              std::string::npos);
    EXPECT_NE(errorOf(json::parse(R"([{"name": "a", "group": "g", "from": "default"},
                                      {"name": "a", "group": "g", "from": "default"}])"))
                  .find("[1] (a).name"),
              std::string::npos);
    EXPECT_NE(errorOf(json::parse(R"([{"name": "a", "group": "g", "from": "default", "extra": 1}])")).find("[0].extra"),
              std::string::npos);
    EXPECT_NE(errorOf(json::parse(R"([{"group": "g", "from": "default"}])")).find("[0].name"), std::string::npos);
}

TEST(FullDataGrid, AGridFileWithANumberNoDoubleHoldsIsAnInputErrorNamingTheFile) {
    const std::string path = ::testing::TempDir() + "/mvr-grid-overflow.json";
    {
        std::ofstream f(path);
        f << R"([{"name": "a", "group": "g", "from": "default", "set": {"full_data.mst_slack": 1e400}}])";
    }
    try {
        bench::parseGridFile(path, runParams());
        ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    std::remove(path.c_str());
}
