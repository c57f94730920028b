// `mvr bench-index --sides 50,63,80,100,126 [--dims 32[,8]] [--repeat 3] [--threads 0] [--set KEY=VALUE]…
//                  [--out DIR]`
//
// The command around bench::runIndexScaling (src/bench/IndexScaling.h): build time and memory of
// the full-data index against the number of points, on the phantom N³ × D for every N and D
// given, `--repeat` rounds each. The index is the one the full_data settings name (the default
// preset's hnsw unless --set says otherwise; full_data.index_subsample applies, so a subsampled
// index is measured by --set full_data.index_subsample=kmeans); --threads is the build's thread
// count (0 or 1: hnswlib's serial, reproducible build; ≥ 2 threaded). Prints one line per round and
// the medians, writes DIR/bench_index.csv.
#ifdef MVR_HAVE_RENDER
#include "CliCommon.h"
#include "Commands.h"

#include "bench/IndexScaling.h"
#include "core/Error.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace mvr::cli {

namespace {

std::vector<int> intList(const std::string& text, const std::string& option) {
    std::vector<int> out;
    for (const std::string& t : splitCommas(text)) {
        std::size_t used = 0;
        int v = 0;
        try {
            v = std::stoi(t, &used);
        } catch (const std::logic_error&) {
            used = 0;
        }
        if (used == 0 || used != t.size()) throw InputError(option, "", "comma-separated integers", "'" + text + "'");
        out.push_back(v);
    }
    return out;
}

struct Opts {
    std::string sides, dims = "32", out = "bench-index";
    std::vector<std::string> set;
    int repeat = 3, threads = 0;
};

} // namespace

Action addBenchIndexCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench-index", "Measure the full-data index's build time and memory against N");
    auto o = std::make_shared<Opts>();
    cmd->add_option("--sides", o->sides, "phantom edge lengths N (N³ voxels), comma-separated")->required();
    cmd->add_option("--dims", o->dims, "values per voxel D, comma-separated")->capture_default_str();
    cmd->add_option("--repeat", o->repeat, "rounds per phantom (median)")->check(CLI::Range(1, 100))->capture_default_str();
    cmd->add_option("--threads", o->threads, "build threads (0 or 1 = hnswlib's serial build)")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    cmd->add_option("--out", o->out, "output folder (bench_index.csv)")->capture_default_str();
    addSetOption(cmd, o->set);
    return [o]() {
        checkSettingAssignments(o->set);
        Scene settingsOnly;
        settingsOnly.settings = RenderSettings{};
        applySettings(settingsOnly, o->set);
        bench::IndexScalingOptions opts;
        opts.sides = intList(o->sides, "--sides");
        opts.dims = intList(o->dims, "--dims");
        opts.repeat = o->repeat;
        opts.params = settingsOnly.settings.fullData;
        opts.params.threads = o->threads;
        for (int n : opts.sides) checkPhantomBytes(n, *std::max_element(opts.dims.begin(), opts.dims.end()), "--sides");
        bench::checkIndexScalingOptions(opts);
        std::filesystem::create_directories(o->out);
        const std::vector<bench::IndexScalingRow> rows = bench::runIndexScaling(opts, [](const std::string& line) {
            std::printf("%s\n", line.c_str());
            std::fflush(stdout);
        });
        const std::filesystem::path csv = std::filesystem::path(o->out) / "bench_index.csv";
        bench::writeIndexScalingCsv(rows, csv);
        std::printf("\n%s\nwrote %s\n", bench::formatIndexScalingTable(rows).c_str(), csv.c_str());
        return 0;
    };
}

} // namespace mvr::cli
#endif
