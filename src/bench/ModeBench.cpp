#include "bench/ModeBench.h"

#include "bench/PeakRss.h"
#include "core/Error.h"
#include "core/ImageSizeText.h"
#include "core/Median.h"
#include "core/SplitCommas.h"
#include "core/io/AtomicFile.h"
#include "render/FullDataRenderer.h"
#include "render/HeadlessContext.h"
#include "render/Renderer.h"
#include "render/gl/GpuBytes.h"
#include "pipeline/SearchResources.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace mvr::bench {

std::string ImageSize::name() const { return std::to_string(width) + "x" + std::to_string(height); }

std::vector<RenderMode> defaultBenchModes() {
    std::vector<RenderMode> out;
    for (const ModeInfo& m : modeTable())
        if (m.family == ModeFamily::Basic || m.family == ModeFamily::Mip) out.push_back(m.mode);
    return out;
}

std::string modeListText(const std::vector<RenderMode>& modes) {
    std::string out;
    for (RenderMode m : modes) out += (out.empty() ? "" : ",") + std::string(renderModeName(m));
    return out;
}

std::vector<RenderMode> parseModeList(const std::string& text, const std::string& option) {
    std::vector<RenderMode> modes;
    for (const std::string& m : splitCommas(text)) {
        const std::optional<RenderMode> mode = parseRenderMode(m);
        if (!mode) throw InputError(option, "", "a comma-separated list of " + renderModeChoices(), "'" + m + "'");
        if (std::find(modes.begin(), modes.end(), *mode) != modes.end())
            throw InputError(option, "", "each mode once", "'" + m + "' twice in '" + text + "'");
        modes.push_back(*mode);
    }
    if (modes.empty()) throw InputError(option, "", "at least one mode", "'" + text + "'");
    return modes;
}

std::vector<ImageSize> parseSizeList(const std::string& text, const std::string& option) {
    std::vector<ImageSize> sizes;
    for (const std::string& s : splitCommas(text)) {
        const auto wh = parseImageSize(s);
        if (!wh) throw InputError(option, "", "WxH with 1 ≤ W, H ≤ 16384", "'" + s + "'");
        const ImageSize size{wh->first, wh->second};
        if (std::find(sizes.begin(), sizes.end(), size) != sizes.end())
            throw InputError(option, "", "each size once", size.name() + " twice in '" + text + "'");
        sizes.push_back(size);
    }
    if (sizes.empty()) throw InputError(option, "", "at least one size WxH", "'" + text + "'");
    return sizes;
}

EssChoice parseEssChoice(const std::string& text, const std::string& option) {
    if (text == "on") return EssChoice::On;
    if (text == "off") return EssChoice::Off;
    if (text == "both") return EssChoice::Both;
    throw InputError(option, "", "on, off or both", "'" + text + "'");
}

void checkOptions(const ModeBenchOptions& o) {
    if (o.modes.empty()) throw InputError("--modes", "", "at least one mode", "none");
    for (std::size_t i = 0; i < o.modes.size(); ++i)
        if (std::find(o.modes.begin(), o.modes.begin() + std::ptrdiff_t(i), o.modes[i]) != o.modes.begin() + std::ptrdiff_t(i))
            throw InputError("--modes", "", "each mode once", std::string(renderModeName(o.modes[i])) + " twice");
    if (o.sizes.empty()) throw InputError("--sizes", "", "at least one size WxH", "none");
    for (std::size_t i = 0; i < o.sizes.size(); ++i) {
        const ImageSize& s = o.sizes[i];
        if (s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384)
            throw InputError("--sizes", "", "WxH with 1 ≤ W, H ≤ 16384", s.name());
        if (std::find(o.sizes.begin(), o.sizes.begin() + std::ptrdiff_t(i), s) != o.sizes.begin() + std::ptrdiff_t(i))
            throw InputError("--sizes", "", "each size once", s.name() + " twice");
    }
    if (o.runs < 1 || o.runs > 1000) throw InputError("--runs", "", "1 to 1000 timed runs", std::to_string(o.runs));
    if (o.warmup < 0 || o.warmup > 100) throw InputError("--warmup", "", "0 to 100 warm-up runs", std::to_string(o.warmup));
}

namespace {

struct Config {
    std::optional<RenderMode> mode; // empty = the baseline
    bool ess = true;
    ModeBenchRow row;
    std::string essName() const { return !mode ? "-" : !modeHasEmptySpaceSkipping(*mode) ? "n/a" : ess ? "on" : "off"; }
    std::string label() const {
        if (!mode) return "baseline";
        return std::string(renderModeName(*mode)) + (modeHasEmptySpaceSkipping(*mode) ? "/ess-" + essName() : "");
    }
    bool fullData() const { return mode && isFullDataMode(*mode); }
};

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

// Measures one image size: the RSS pass, the warm-up, the timed rounds.
class SizeRun {
public:
    SizeRun(Scene& scene, HeadlessContext& ctx, const ModeBenchOptions& o, const ModeBenchProgress& p, ImageSize size,
            Renderer& modeRenderer, Renderer& baseRenderer)
        : scene_(scene), ctx_(ctx), o_(o), p_(p), size_(size), name_(size.name()), mode_(modeRenderer),
          base_(baseRenderer), cam_(scene.effectiveCamera()) {}

    std::vector<Config> run() {
        const std::vector<bool> essList =
            o_.ess == EssChoice::Both ? std::vector<bool>{true, false} : std::vector<bool>{o_.ess == EssChoice::On};
        std::vector<Config> configs{Config{}};
        for (RenderMode m : o_.modes) {
            if (!modeHasEmptySpaceSkipping(m)) {
                configs.push_back(Config{m, essList.front(), {}}); // the same pass either way: once
                continue;
            }
            for (bool ess : essList) configs.push_back(Config{m, ess, {}});
        }
        if (o_.peakRss) {
            // Full-data modes last: the index they build stays in memory (IndexProvider).
            for (int pass = 0; pass < 2; ++pass)
                for (Config& c : configs)
                    if (c.fullData() == (pass == 1)) measureRss(c);
        }
        for (Config& c : configs)
            for (int i = 0; i < o_.warmup; ++i) tick(c, -1, renderOnce(c, mode_), true, true);
        for (int run = 0; run < o_.runs; ++run)
            for (std::size_t k = 0; k < configs.size(); ++k) {
                Config& c = configs[k];
                c.row.times.push_back(renderOnce(c, mode_));
                tick(c, run, c.row.times.back(), k == 0, k + 1 == configs.size());
            }
        return configs;
    }

private:
    void tick(const Config& c, int run, double ms, bool first, bool last) {
        if (p_.tick) p_.tick({name_, c.label(), run, o_.runs, ms, first, last});
    }

    // One frame from a renderer of its own between a reset and a read of the high-water mark, in a
    // GL context of its own: a driver may keep the textures of a context's last draw referenced
    // until that context draws again (llvmpipe, whose textures live in this process, does), so a
    // renderer dropped in the shared context would leave its tables in the next mode's peak.
    // Destroying the context releases them. The context is made before the reset: its own few MB
    // are no part of the mode.
    void measureRss(Config& c) {
        {
            std::unique_ptr<HeadlessContext> ownContext = HeadlessContext::create(ctx_.backend());
            if (!resetPeakRss()) {
                ownContext.reset();
                ctx_.makeCurrent();
                if (p_.rss) p_.rss(name_, c.label(), -1);
                return;
            }
            const std::int64_t gpuBefore = gl::liveGpuBytes();
            gl::resetPeakGpuBytes();
            {
                Renderer own(ownContext->limits());
                renderWith(c, own, own);
            }
            c.row.peakRssBytes = peakRssBytes();
            c.row.gpuTableBytes = gl::peakGpuBytes() - gpuBefore;
            c.row.indexBytes = std::int64_t(pipeline::IndexProvider::shared().memoryBytes());
            c.row.budgetBytes = scene_.volume->voxelCount() * scene_.volume->dims() * std::int64_t(sizeof(float)) +
                                c.row.indexBytes + c.row.gpuTableBytes + c.row.cpuTableBytes;
        }
        ctx_.makeCurrent();
        if (p_.rss) p_.rss(name_, c.label(), c.row.peakRssBytes);
    }

    double renderOnce(Config& c, Renderer& r) { return renderWith(c, r, base_); }

    double renderWith(Config& c, Renderer& r, Renderer& base) {
        const int w = size_.width, h = size_.height;
        if (!c.mode) return base.renderBaseline(scene_, cam_, w, h, BaselinePass::Composite1D).gpuMs;
        scene_.settings.mode = *c.mode;
        scene_.settings.emptySpaceSkipping = c.ess;
        if (c.fullData()) {
            // A repeat of the same view would only find its positions cached: every run is a new
            // view's frame (the index stays in memory), positions and composite.
            Renderer fresh(ctx_.limits());
            if (p_.stages) fresh.fullData().setProgress(p_.stages("[" + name_ + " " + c.label() + "]"));
            const FrameStats st = fresh.render(scene_, cam_, w, h);
            c.row.bricks = st.bricks;
            c.row.cpuTableBytes = std::int64_t(fresh.fullData().cpuTableBytes());
            return st.cpuPrepareMs + st.gpuMs;
        }
        const FrameStats st = r.render(scene_, cam_, w, h);
        c.row.bricks = st.bricks;
        return st.gpuMs;
    }

    Scene& scene_;
    HeadlessContext& ctx_;
    const ModeBenchOptions& o_;
    const ModeBenchProgress& p_;
    ImageSize size_;
    std::string name_;
    Renderer& mode_;
    Renderer& base_;
    Camera cam_;
};

} // namespace

ModeBenchResult runModeBench(Scene& scene, HeadlessContext& ctx, const ModeBenchOptions& o,
                             const ModeBenchProgress& progress) {
    checkOptions(o);
    if (!scene.volume) throw InputError("<scene>", "volume", "a volume to render", "none");
    ModeBenchResult res;
    res.backend = std::string(glBackendName(ctx.backend()));
    res.renderer = ctx.description();
    res.glRenderer = ctx.limits().renderer;
    res.runs = o.runs;
    res.essBoth = o.ess == EssChoice::Both;
    const VolumeSize vs = scene.volume->size();
    res.volumeBytes = scene.volume->voxelCount() * scene.volume->dims() * std::int64_t(sizeof(float));
    char whatBuf[512];
    std::snprintf(whatBuf, sizeof whatBuf, "%s (%dx%dx%d, D %d, step %g)", scene.name.c_str(), vs.x, vs.y, vs.z,
                  scene.volume->dims(), scene.settings.stepSize);
    res.what = whatBuf;
    // Two renderers: the baseline and mip both use the one-channel table, so sharing one renderer
    // would rebuild it whenever the round-robin alternates them.
    Renderer modeRenderer(ctx.limits()), baseRenderer(ctx.limits());
    for (const ImageSize& size : o.sizes) {
        std::vector<Config> configs = SizeRun(scene, ctx, o, progress, size, modeRenderer, baseRenderer).run();
        const double base = median(configs[0].row.times);
        for (Config& c : configs) {
            ModeBenchRow& r = c.row;
            r.size = size.name();
            r.mode = c.mode ? std::string(renderModeName(*c.mode)) : "baseline";
            r.ess = c.essName();
            r.median = median(r.times);
            r.min = *std::min_element(r.times.begin(), r.times.end());
            r.max = *std::max_element(r.times.begin(), r.times.end());
            r.ratio = base > 0 ? r.median / base : NAN;
            res.rows.push_back(r);
        }
        if (!res.essBoth) continue;
        for (RenderMode m : o.modes) {
            // A mode without an occupancy grid renders the same pass either way and was measured
            // once: its speed-up is n/a (NaN).
            const Config *on = nullptr, *off = nullptr;
            for (const Config& c : configs)
                if (c.mode == m && modeHasEmptySpaceSkipping(m)) (c.ess ? on : off) = &c;
            double sp = NAN;
            if (on && off) {
                const double mOn = median(on->row.times), mOff = median(off->row.times);
                sp = on->row.bricks > 0 && mOn > 0 ? mOff / mOn : NAN;
            }
            res.speedups.push_back({size.name(), std::string(renderModeName(m)), sp});
        }
    }
    return res;
}

void writeBenchCsv(const ModeBenchResult& res, const std::filesystem::path& path) {
    io::AtomicFile file(path);
    std::ofstream& csv = file.stream();
    csv << "size,mode,ess,median_ms,min_ms,max_ms,ratio_to_baseline,runs,backend,renderer_string,"
           "peak_rss_bytes,volume_bytes,rss_to_volume,gl_renderer,index_bytes,gpu_table_bytes,cpu_table_bytes,"
           "budget_bytes,rss_to_budget\n";
    char buf[160];
    for (const ModeBenchRow& r : res.rows) {
        std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f,%.4f,%d", r.median, r.min, r.max, r.ratio, int(r.times.size()));
        csv << r.size << ',' << r.mode << ',' << r.ess << ',' << buf << ',' << res.backend << ','
            << csvField(res.renderer) << ',';
        if (r.peakRssBytes >= 0) {
            std::snprintf(buf, sizeof buf, "%lld,%lld,%.3f", static_cast<long long>(r.peakRssBytes),
                          static_cast<long long>(res.volumeBytes),
                          res.volumeBytes > 0 ? double(r.peakRssBytes) / double(res.volumeBytes) : NAN);
            csv << buf;
        } else {
            csv << ',' << res.volumeBytes << ',';
        }
        csv << ',' << csvField(res.glRenderer) << ',';
        if (r.peakRssBytes >= 0 && r.budgetBytes > 0) {
            std::snprintf(buf, sizeof buf, "%lld,%lld,%lld,%lld,%.3f", static_cast<long long>(r.indexBytes),
                          static_cast<long long>(r.gpuTableBytes), static_cast<long long>(r.cpuTableBytes),
                          static_cast<long long>(r.budgetBytes), double(r.peakRssBytes) / double(r.budgetBytes));
            csv << buf;
        } else {
            csv << ",,,,";
        }
        csv << '\n';
    }
    file.commit();
}

void writeEssSpeedupCsv(const ModeBenchResult& res, const std::filesystem::path& path) {
    io::AtomicFile file(path);
    std::ofstream& csv = file.stream();
    csv << "size,mode,speedup\n";
    for (const EssSpeedup& s : res.speedups)
        csv << s.size << ',' << s.mode << ',' << (std::isfinite(s.speedup) ? std::to_string(s.speedup) : "n/a") << '\n';
    file.commit();
}

std::string formatModeBenchTable(const ModeBenchResult& res) {
    std::string out;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-10s %-17s %-4s %10s %10s %10s %8s %10s %7s %10s %8s\n", "size", "mode", "ess", "median ms",
                  "min ms", "max ms", "ratio", "peak RSS", "/data", "budget", "/budget");
    out += buf;
    for (const ModeBenchRow& r : res.rows) {
        std::string rss = "n/a", per = "n/a", budget = "n/a", perBudget = "n/a";
        if (r.peakRssBytes >= 0 && r.budgetBytes > 0) {
            std::snprintf(buf, sizeof buf, "%.0f MB", double(r.budgetBytes) / 1e6);
            budget = buf;
            std::snprintf(buf, sizeof buf, "%.2fx", double(r.peakRssBytes) / double(r.budgetBytes));
            perBudget = buf;
        }
        if (r.peakRssBytes >= 0) {
            std::snprintf(buf, sizeof buf, "%.0f MB", double(r.peakRssBytes) / 1e6);
            rss = buf;
            std::snprintf(buf, sizeof buf, "%.2fx", double(r.peakRssBytes) / double(std::max<std::int64_t>(res.volumeBytes, 1)));
            per = buf;
        }
        std::snprintf(buf, sizeof buf, "%-10s %-17s %-4s %10.1f %10.1f %10.1f %7.2fx %10s %7s %10s %8s\n", r.size.c_str(),
                      r.mode.c_str(), r.ess.c_str(), r.median, r.min, r.max, r.ratio, rss.c_str(), per.c_str(),
                      budget.c_str(), perBudget.c_str());
        out += buf;
    }
    std::snprintf(buf, sizeof buf, "volume %.4g MB of voxel values; peak RSS: the process while one frame renders from a fresh renderer; "
                  "budget: volume + index + the mode's GL textures/buffers (or the CPU copies it composites from instead)\n",
                  double(res.volumeBytes) / 1e6);
    out += buf;
    if (!res.essBoth) return out;
    out += "\nESS speed-up (median ESS off / median ESS on):\n";
    for (const EssSpeedup& s : res.speedups) {
        if (std::isfinite(s.speedup))
            std::snprintf(buf, sizeof buf, "%-10s %-10s %7.2fx\n", s.size.c_str(), s.mode.c_str(), s.speedup);
        else
            std::snprintf(buf, sizeof buf, "%-10s %-10s     n/a (no empty-space skipping in this mode)\n",
                          s.size.c_str(), s.mode.c_str());
        out += buf;
    }
    return out;
}

} // namespace mvr::bench
