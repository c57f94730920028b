#include "CliCommon.h"

#include "core/Error.h"
#include "core/ImageSizeText.h"
#include "core/SettingsSchema.h"

#include "core/Phantom.h"
#include "core/Volume.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <sstream>

#include <unistd.h>

namespace mvr::cli {

std::pair<int, int> parseSize(const std::string& s, const std::string& option) {
    if (const auto size = parseImageSize(s)) return *size;
    throw CLI::ValidationError(option, "expected WxH with 1 ≤ W, H ≤ 16384, got '" + s + "'");
}

RenderMode parseModeOption(const std::string& s) {
    auto m = parseRenderMode(s);
    if (!m) throw CLI::ValidationError("--mode", "expected one of " + renderModeChoices() + ", got '" + s + "'");
    return *m;
}

void checkSettingAssignments(const std::vector<std::string>& assignments) {
    RenderSettings scratch;
    for (const std::string& a : assignments) {
        try {
            applySettingAssignment(scratch, a, "--set");
        } catch (const InputError& e) {
            throw CLI::ValidationError(std::string(e.what())); // already names "--set" (its source)
        }
    }
}

void applySettings(Scene& scene, const std::vector<std::string>& assignments) {
    for (const std::string& a : assignments) applySettingAssignment(scene.settings, a, "--set");
    scene.settings.validate("--set", scene.volume ? scene.volume->dims() : 0);
}

void addSetOption(CLI::App* cmd, std::vector<std::string>& assignments) {
    cmd->add_option("--set", assignments,
                    "override a setting, key=value (repeatable; `mvr settings` lists the keys)")
        ->allow_extra_args(false)
        ->type_name("KEY=VALUE");
}

#ifdef MVR_HAVE_RENDER
void addGlOption(CLI::App* cmd, std::string& gl) {
    const std::string names = availableGlBackendNames("|");
    const std::string fallback(glBackendName(availableGlBackends().front()));
    cmd->add_option("--gl", gl, "GL backend " + names + " (the ones this build has; default: $MVR_GL or " + fallback + ")")
        ->check(CLI::Validator(
            [](std::string& value) -> std::string {
                try {
                    (void)parseAvailableGlBackend(value);
                    return {};
                } catch (const std::invalid_argument& e) {
                    return e.what();
                }
            },
            "BACKEND", "GL backend"));
}

GlBackend glBackendOption(const std::string& gl) {
    return gl.empty() ? defaultGlBackend() : parseAvailableGlBackend(gl);
}
#endif

PhantomParams phantomOption(const std::string& spec) {
    const std::vector<std::string> parts = splitCommas(spec);
    PhantomParams p;
    try {
        if (parts.empty() || parts.size() > 2) throw std::invalid_argument(spec);
        // The whole text must be the number ("16abc" is not 16).
        auto whole = [](const std::string& t) {
            std::size_t used = 0;
            const int v = std::stoi(t, &used);
            if (used != t.size()) throw std::invalid_argument(t);
            return v;
        };
        p.size = whole(parts[0]);
        if (parts.size() == 2) p.dims = whole(parts[1]);
        if (p.size < 2 || p.size > 1024 || p.dims < 1 || p.dims > 4096) throw std::invalid_argument(spec);
    } catch (const std::logic_error&) {
        throw CLI::ValidationError("--phantom", "expected N or N,D (2 ≤ N ≤ 1024, 1 ≤ D ≤ 4096), got '" + spec + "'");
    }
    checkPhantomBytes(p.size, p.dims, "--phantom");
    return p;
}

Scene phantomSceneOption(const std::string& spec) {
    const PhantomParams p = phantomOption(spec);
    std::printf("generating the phantom %d³ × %d ...\n", p.size, p.dims);
    std::fflush(stdout);
    return makePhantomScene(makePhantom(p));
}

std::int64_t phantomByteLimit() {
    std::int64_t limit = Volume::kMaxValues * std::int64_t(sizeof(float));
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && pageSize > 0) limit = std::min(limit, std::int64_t(pages) * std::int64_t(pageSize));
    return limit;
}

void checkPhantomBytes(int size, int dims, const std::string& options) {
    // size ≤ 1024 and dims ≤ 4096 (checked before): the product is < 2^44 and fits in int64.
    const std::int64_t bytes = std::int64_t(size) * size * size * dims * std::int64_t(sizeof(float));
    const std::int64_t limit = phantomByteLimit();
    if (bytes <= limit) return;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "the phantom %d³ × %d needs N³·D·4 = %lld bytes (%.1f GiB) of voxel values, more than the %lld "
                  "bytes (%.1f GiB) allowed (the smaller of the volume cap, %lld values = 64 GiB of float, and this "
                  "machine's memory); choose a smaller size or fewer dims",
                  size, dims, static_cast<long long>(bytes), double(bytes) / double(1ll << 30),
                  static_cast<long long>(limit), double(limit) / double(1ll << 30),
                  static_cast<long long>(Volume::kMaxValues));
    throw CLI::ValidationError(options, buf);
}

std::string progressLine(const std::string& prefix, const std::string& stage, double fraction, bool bar) {
    const double f = std::clamp(fraction, 0.0, 1.0);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %-20s ", prefix.c_str(), stage.c_str());
    std::string line = buf;
    if (bar) {
        constexpr int kWidth = 24;
        const int filled = int(f * kWidth);
        line += "[" + std::string(std::size_t(filled), '#') + std::string(std::size_t(kWidth - filled), '.') + "] ";
    }
    std::snprintf(buf, sizeof buf, "%3d %%", int(f * 100.0));
    return line + buf;
}

std::function<void(double, const std::string&)> stderrProgress(std::string prefix) {
    return progressPrinter(std::move(prefix), stderr, ::isatty(2) != 0);
}

std::function<void(double, const std::string&)> progressPrinter(std::string prefix, std::FILE* out, bool terminal,
                                                                 double minSeconds) {
    struct State {
        std::mutex m;
        std::string stage;
        int step = -1;
        bool open = false;    // a terminal line without its newline yet
        bool started = false; // anything printed yet
        std::size_t width = 0; // of the open terminal line (to blank a longer one)
        std::chrono::steady_clock::time_point last{};
    };
    auto st = std::make_shared<State>();
    return [st, terminal, out, minSeconds, prefix = std::move(prefix)](double f, const std::string& stage) {
        const int pct = std::clamp(int(f * 100.0), 0, 100);
        const bool end = f >= 1.0;
        // A terminal redraws its bar every percent; a log gets a stage's start and end, and in
        // between a line per 10 % at most every minSeconds (no \r, no flood).
        const int step = terminal ? pct : (end ? 10 : pct / 10);
        std::lock_guard<std::mutex> lock(st->m);
        const bool newStage = stage != st->stage;
        if (!newStage && step == st->step) return;
        const auto now = std::chrono::steady_clock::now();
        if (!terminal && !newStage && !end &&
            std::chrono::duration<double>(now - st->last).count() < minSeconds)
            return;
        // On a terminal the caller's stdout line may be unfinished (bench's "run k/N:" line): the
        // first report starts a line of its own instead of overwriting it with \r.
        if (terminal && (!st->started || (st->open && newStage))) std::fputc('\n', out);
        st->started = true;
        st->stage = stage;
        st->step = step;
        st->last = now;
        const std::string line = progressLine(prefix, stage, f, terminal);
        if (terminal) {
            const std::size_t pad = st->width > line.size() ? st->width - line.size() : 0;
            std::fprintf(out, "\r%s%s%s", line.c_str(), std::string(pad, ' ').c_str(), end ? "\n" : "");
            st->open = !end;
            st->width = end ? 0 : line.size();
        } else {
            std::fprintf(out, "%s\n", line.c_str());
        }
        std::fflush(out);
    };
}

} // namespace mvr::cli
