// The CSVs and the console table of `mvr bench-full` (FullDataBench.h).
#include "bench/FullDataBench.h"

#include "core/Median.h"
#include "core/io/AtomicFile.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace mvr::bench {

namespace {
std::string fmt(double v, const char* f = "%.4g") {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}
const FullDataBenchRow* referenceRow(const std::vector<FullDataBenchRow>& rows) {
    const FullDataBenchRow* reference = nullptr;
    for (const FullDataBenchRow& r : rows)
        if (r.c.name == "reference") reference = &r;
    return reference;
}
} // namespace

void writeFullDataCsv(const std::vector<FullDataBenchRow>& rows, const FullDataBenchRun& run,
                      const std::filesystem::path& path) {
    const FullDataBenchRow* reference = referenceRow(rows);
    io::AtomicFile file(path);
    std::ofstream& f = file.stream();
    f << "config,group,backend,M,efC,ef,nlist,nprobe,k,mst,mst_slack,aggregation,skip_masked,wave_ert,retire_factor,"
         "refine_spread,refine_ef,tight_cells,corner_seed,field,exact_max_points,mixture_search,library_search,"
         "index_subsample,index_subsample_fraction,index_points,"
         "rays_measured,rays_frame,samples_measured,samples_frame,searched,searched_by_cell,tight,corner,air,"
         "air_searched,retired_rays,seconds_measured,seconds_per_frame,us_per_sample,speedup_vs_reference,"
         "field_build_s,region_error,region_error_common,image_mean_abs,image_over_2_255,relevant_samples,relevant_tight,"
         "region_error_in_tight,exact_queries,exact_seconds,index,index_build_s,index_load_s\n";
    for (const FullDataBenchRow& r : rows) {
        const FullDataParams& p = r.c.params;
        f << '"' << r.c.name << "\"," << r.c.group << ',' << annBackendName(p.backend) << ',' << p.M << ','
          << p.efConstruction << ',' << p.ef << ',' << p.nlist << ',' << p.nprobe << ',' << p.k << ',' << p.mstFilter
          << ',' << p.mstSlack << ',' << aggregationName(p.aggregation) << ',' << p.skipMasked << ',' << p.waveErt << ','
          << p.retireFactor << ',' << p.refineSpread << ',' << p.refineEf << ',' << p.skipTightCells << ','
          << p.seedFromCorner << ',' << p.fieldFactor << ',' << p.exactMaxPoints << ',' << p.mixtureSearch << ','
          << p.librarySearch << ',' << indexSubsampleName(p.indexSubsample) << ',' << p.indexSubsampleFraction << ','
          << r.indexPoints << ',' << run.raysMeasured << ',' << run.raysFrame << ',' << run.samplesMeasured << ','
          << run.samplesFrame << ',' << r.counts.searched << ',' << r.counts.byCell << ',' << r.counts.tight << ','
          << r.counts.corner << ',' << r.counts.air << ',' << r.counts.airSearched << ',' << r.retired << ','
          << fmt(r.seconds, "%.6g") << ',' << fmt(r.frameSeconds, "%.6g") << ',' << fmt(r.usPerSample, "%.6g") << ','
          << (reference ? fmt(reference->frameSeconds / std::max(r.frameSeconds, 1e-12), "%.4g") : "") << ','
          << fmt(r.fieldBuildSeconds, "%.4g") << ',' << fmt(r.regionOwn, "%.6g") << ',' << fmt(r.regionCommon, "%.6g")
          << ',' << fmt(r.imageMeanAbs, "%.6g") << ',' << fmt(r.imageOver, "%.6g") << ',' << r.relevant << ','
          << (r.relevantTight >= 0 ? std::to_string(r.relevantTight) : std::string()) << ','
          << (r.relevantTight >= 0
                  ? fmt(double(r.differTight) / double(std::max<std::int64_t>(r.relevant, 1)), "%.6g")
                  : std::string())
          << ',' << run.exactQueries << ',' << fmt(run.exactSeconds, "%.4g") << ',' << r.index << ','
          << (r.index == "disk" ? std::string() : fmt(r.indexBuildSeconds, "%.4g")) << ','
          << (r.index == "disk" ? fmt(r.indexLoadSeconds, "%.4g") : std::string()) << '\n';
    }
    file.commit();
}

std::string formatFullDataTable(const std::vector<FullDataBenchRow>& rows) {
    const FullDataBenchRow* reference = referenceRow(rows);
    std::string out;
    char buf[512];
    // "build s": the index's build (shared rows repeat the build of the row that made it; "disk":
    // loaded, no build), plus the position field's for field rows.
    std::snprintf(buf, sizeof buf, "%-28s %10s %9s %9s %-6s %8s %10s %10s %9s %9s\n", "config", "s/frame", "µs/samp",
                  "speedup", "index", "build s", "region", "common", "img|Δ|", ">2/255");
    out += buf;
    for (const FullDataBenchRow& r : rows) {
        const std::string build =
            r.index == "disk" ? std::string("-") : fmt(r.indexBuildSeconds + r.fieldBuildSeconds, "%.1f");
        std::snprintf(buf, sizeof buf, "%-28s %10.3f %9.3f %9.1f %-6s %8s %10.5f %10.5f %9.5f %9.4f\n",
                      r.c.name.c_str(), r.frameSeconds, r.usPerSample,
                      reference ? reference->frameSeconds / std::max(r.frameSeconds, 1e-12) : 0.0, r.index.c_str(),
                      build.c_str(), r.regionOwn, r.regionCommon, r.imageMeanAbs, r.imageOver);
        out += buf;
    }
    return out;
}

void writeFramesCsv(const std::vector<FullDataFrameRow>& frames, const std::filesystem::path& path) {
    io::AtomicFile file(path);
    std::ofstream& f = file.stream();
    f << "config,seconds_whole_view,speedup_vs_first,rounds,seconds_each\n";
    const double first = median(frames.front().seconds);
    for (const FullDataFrameRow& fr : frames) {
        const double m = median(fr.seconds);
        std::string each;
        for (double t : fr.seconds) each += (each.empty() ? "" : " ") + fmt(t, "%.4g");
        f << '"' << fr.name << "\"," << fmt(m, "%.6g") << ',' << fmt(first / m, "%.4g") << ',' << fr.seconds.size()
          << ",\"" << each << "\"\n";
    }
    file.commit();
}

std::string formatFrames(const std::vector<FullDataFrameRow>& frames) {
    std::string out;
    char buf[512];
    const double first = median(frames.front().seconds);
    for (const FullDataFrameRow& fr : frames) {
        const double m = median(fr.seconds);
        std::string each;
        for (double t : fr.seconds) each += (each.empty() ? "" : " ") + fmt(t, "%.4g");
        std::snprintf(buf, sizeof buf, "  %-28s %9.2f s median of %zu (%s)  (%.1f× faster than %s)\n", fr.name.c_str(), m,
                      fr.seconds.size(), each.c_str(), first / m, frames.front().name.c_str());
        out += buf;
    }
    return out;
}

} // namespace mvr::bench
