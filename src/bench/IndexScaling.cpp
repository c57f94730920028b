#include "bench/IndexScaling.h"

#include "ann/IndexSubsample.h"
#include "ann/NeighborIndexFactory.h"
#include "ann/VoxelIndexSource.h"
#include "bench/PeakRss.h"
#include "core/Error.h"
#include "core/Median.h"
#include "core/Phantom.h"

#include <algorithm>
#include <chrono>
#include <malloc.h>
#include <sys/resource.h>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace mvr::bench {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double cpuSeconds() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
    return sec(u.ru_utime) + sec(u.ru_stime);
}

} // namespace

void checkIndexScalingOptions(const IndexScalingOptions& o) {
    if (o.sides.empty()) throw InputError("--sides", "", "phantom edge lengths N (2 ≤ N ≤ 1024)", "none");
    for (int n : o.sides)
        if (n < 2 || n > 1024) throw InputError("--sides", "", "2 ≤ N ≤ 1024", std::to_string(n));
    if (o.dims.empty()) throw InputError("--dims", "", "values per voxel D (1 ≤ D ≤ 4096)", "none");
    for (int d : o.dims)
        if (d < 1 || d > 4096) throw InputError("--dims", "", "1 ≤ D ≤ 4096", std::to_string(d));
    if (o.repeat < 1 || o.repeat > 100) throw InputError("--repeat", "", "1…100", std::to_string(o.repeat));
    (void)ann::makeNeighborIndex(o.params); // the backend parameters (InputError naming the setting)
}

std::vector<IndexScalingRow> runIndexScaling(const IndexScalingOptions& o,
                                             const std::function<void(const std::string&)>& log) {
    checkIndexScalingOptions(o);
    std::vector<IndexScalingRow> rows;
    for (int d : o.dims) {
        for (int side : o.sides) {
            PhantomParams pp;
            pp.size = side;
            pp.dims = d;
            const Phantom ph = makePhantom(pp);
            const Volume& vol = ph.volume;
            for (int round = 1; round <= o.repeat; ++round) {
                IndexScalingRow row;
                row.side = side;
                row.dims = d;
                row.round = round;
                row.voxels = vol.voxelCount();
                ::malloc_trim(0); // the previous round's freed heap back to the system, else it is reused unseen
                const bool reset = resetPeakRss();
                row.rssBefore = currentRssBytes();
                auto t0 = std::chrono::steady_clock::now();
                const ann::VoxelIndexSource full = ann::VoxelIndexSource::fromVolume(vol, {}, o.params.threads);
                row.dedupSeconds = since(t0);
                row.unique = full.uniqueCount();
                const ann::SubsamplePlan plan = ann::planSubsample(o.params, full.uniqueCount());
                ann::VoxelIndexSource chosen = full;
                if (plan.active()) { // as ann::IndexCache builds: the subsample is chosen from a gathered copy
                    const std::vector<float> data = full.gatherUnique(vol, o.params.threads);
                    t0 = std::chrono::steady_clock::now();
                    const double c0 = cpuSeconds();
                    chosen = full.subset(ann::chooseSubsample(data.data(), full.uniqueCount(), d, plan));
                    row.subsampleSeconds = since(t0);
                    row.subsampleCpuSeconds = cpuSeconds() - c0;
                }
                row.points = chosen.uniqueCount();
                auto index = ann::makeNeighborIndex(o.params);
                t0 = std::chrono::steady_clock::now();
                const double c0 = cpuSeconds();
                index->buildRows(vol.values().data(), chosen.representatives(), d, chosen.representatives());
                row.buildSeconds = since(t0);
                row.buildCpuSeconds = cpuSeconds() - c0;
                row.indexBytes = std::int64_t(index->memoryBytes());
                const std::int64_t peak = peakRssBytes();
                row.peakRssDelta = reset && peak >= 0 && row.rssBefore >= 0 ? peak - row.rssBefore : -1;
                row.index = index->name() + (plan.active() ? " " + plan.describe() : std::string());
                if (log) {
                    char buf[256];
                    std::snprintf(buf, sizeof buf, "%d³×%d round %d: %lld points, build %.2f s (CPU %.2f s; + subsample %.2f s), "
                                  "index %.1f MB, peak RSS +%.1f MB",
                                  side, d, round, static_cast<long long>(row.points), row.buildSeconds,
                                  row.buildCpuSeconds, row.subsampleSeconds, double(row.indexBytes) / 1e6, double(row.peakRssDelta) / 1e6);
                    log(buf);
                }
                rows.push_back(row);
            }
        }
    }
    return rows;
}

void writeIndexScalingCsv(const std::vector<IndexScalingRow>& rows, const std::filesystem::path& path) {
    const std::filesystem::path tmp = path.string() + ".tmp";
    {
        std::ofstream f(tmp);
        if (!f) throw InputError(path.string(), "", "a writable file", "cannot open");
        f << "side,dims,round,voxels,unique,points,dedup_s,subsample_s,build_s,subsample_cpu_s,build_cpu_s,index_bytes,"
             "rss_before_bytes,"
             "peak_rss_delta_bytes,index\n";
        for (const IndexScalingRow& r : rows)
            f << r.side << ',' << r.dims << ',' << r.round << ',' << r.voxels << ',' << r.unique << ',' << r.points
              << ',' << r.dedupSeconds << ',' << r.subsampleSeconds << ',' << r.buildSeconds << ',' << r.subsampleCpuSeconds
              << ',' << r.buildCpuSeconds << ',' << r.indexBytes
              << ',' << r.rssBefore << ',' << r.peakRssDelta << ",\"" << r.index << "\"\n";
        if (!f.flush()) throw InputError(path.string(), "", "a writable file", "write failed");
    }
    std::filesystem::rename(tmp, path);
}

std::string formatIndexScalingTable(const std::vector<IndexScalingRow>& rows) {
    struct Agg {
        std::int64_t points = 0;
        std::vector<double> build, cpu, sub, bytes, rss;
    };
    std::vector<std::pair<std::pair<int, int>, Agg>> order;
    for (const IndexScalingRow& r : rows) {
        auto it = std::find_if(order.begin(), order.end(), [&](const auto& e) { return e.first == std::pair(r.side, r.dims); });
        if (it == order.end()) {
            order.push_back({{r.side, r.dims}, {}});
            it = order.end() - 1;
        }
        it->second.points = r.points;
        it->second.build.push_back(r.buildSeconds);
        it->second.cpu.push_back(r.buildCpuSeconds);
        it->second.sub.push_back(r.subsampleSeconds);
        it->second.bytes.push_back(double(r.indexBytes));
        it->second.rss.push_back(double(r.peakRssDelta));
    }
    std::ostringstream s;
    s << "   N³ ×  D      points  rounds  build s (median)  build CPU s  subsample s  CPU µs/point  per-point vs first  "
         "index MB  peak RSS +MB\n";
    double first = 0;
    for (const auto& [key, a] : order) {
        const double b = median(a.build), c = median(a.cpu), perPoint = c / double(std::max<std::int64_t>(a.points, 1));
        if (first == 0) first = perPoint;
        char buf[256];
        std::snprintf(buf, sizeof buf, "%4d³ × %2d  %10lld  %6zu  %16.2f  %11.2f  %11.2f  %12.2f  %18.2f  %8.1f  %12.1f\n",
                      key.first, key.second, static_cast<long long>(a.points), a.build.size(), b, c, median(a.sub),
                      perPoint * 1e6, perPoint / first, median(a.bytes) / 1e6, median(a.rss) / 1e6);
        s << buf;
    }
    return s.str();
}

} // namespace mvr::bench
