// mvr_render_regress --case FILE --backend osmesa|egl --out DIR [--update] [--refs DIR] [--tolerances FILE]
//
// Renders one regression case (every variant of it) and compares each image with the case's
// reference PNG and, when the case asks, with the CPU oracle. On a mismatch it writes
// <out>/<name>[.variantK].{rendered,reference,diff}.png (and .oracle/.oracle-diff.png), prints the
// statistics and exits 1. --update rewrites the reference from the first variant; the other
// variants are still compared with it, so an update cannot paper over a variant that differs.
// Every variant's float image must be finite and in [0, 1] (else the variant fails, whatever the
// images compare like). An unreadable (corrupt, truncated) reference is a mismatch like a missing
// one, and --update replaces it. Failure images of an earlier run are removed first.
// Exit codes: 0 pass, 1 image mismatch or missing/unreadable reference, 2 invalid case/usage, 3 GL failure.
#include "ImageCompare.h"
#include "RegressionCase.h"
#include "Tolerance.h"

#include "core/Error.h"
#include "core/StrictJson.h"
#include "core/io/Png.h"
#include "render/HeadlessContext.h"
#include "render/ReferenceRenderer.h"
#include "render/oracle/FullDataOracle.h"
#include "render/Renderer.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;
using namespace mvr;
using namespace mvr::test;

namespace {

constexpr double kDiffGain = 16.0; // a 1/255 difference shows as 16/255

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Options {
    std::string casePath, backend, out, refs, tolerances, bitstable;
    bool update = false;
    std::string corruptFloat; // self-test only: nan|inf|range written into the float image (hidden)
};

// The command that (re)creates the reference: the same options as this run, plus --update.
std::string updateCommand(const Options& o) {
    std::string cmd = "mvr_render_regress --case " + o.casePath + " --backend " + o.backend + " --out " + o.out;
    if (!o.refs.empty()) cmd += " --refs " + o.refs;
    if (!o.tolerances.empty()) cmd += " --tolerances " + o.tolerances;
    return cmd + " --update";
}

// Failure images a variant may write; all are removed before the variant runs, so what <out>
// holds for a tag is from the latest run only.
constexpr const char* kFailureSuffixes[] = {"rendered", "reference", "diff", "oracle", "oracle-diff"};

// The self-test hook (--selftest-corrupt-float): the harness must catch what a broken shader
// could produce. Written into the first value (red of the top-left pixel).
void corrupt(std::vector<float>& f, const std::string& kind) {
    if (kind.empty() || f.empty()) return;
    f[0] = kind == "nan" ? std::numeric_limits<float>::quiet_NaN()
         : kind == "inf" ? std::numeric_limits<float>::infinity()
                         : -0.25f; // "range"
    std::printf("  self-test: float image value 0 set to %g\n", double(f[0]));
}

bool sameImage(const io::Image8& a, const io::Image8& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

// The bit-stable rule (README.md, "Bit-stable references"): on llvmpipe a case's image equals its
// reference exactly; a case that may differ is named in the file with its pixel allowance and why.
struct BitStable {
    bool enabled = false;  // --bitstable given and the driver is llvmpipe
    std::string why;       // why the check does not run (printed), empty when enabled
    std::int64_t allowed = 0;
    std::string reason;    // the named exception's reason
};

BitStable loadBitStable(const std::string& file, const std::string& caseName, const std::string& driver) {
    BitStable b;
    if (file.empty()) return b;
    if (driver.find("llvmpipe") == std::string::npos) {
        b.why = "not llvmpipe (" + driver + "), whose images are not known to be bit-stable";
        return b;
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file, "", "a readable bit-stable exception file");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError(file, "<syntax>", "valid JSON", e.what());
    }
    if (!j.is_object()) throw InputError(file, "", "an object", jsonTypeName(j));
    StrictObject root(j, "", file);
    (void)root.string("description", "");
    const nlohmann::json& ex = root.at("exceptions");
    if (!ex.is_object()) root.fail("exceptions", "an object of case name → {pixels, reason}");
    StrictObject list(ex, "exceptions", file);
    for (const auto& [name, value] : ex.items()) {
        (void)value;
        StrictObject e = list.object(name);
        const double px = e.number("pixels", 0.0, 1e9);
        const std::string reason = e.string("reason", "");
        if (reason.empty()) e.fail("reason", "a non-empty reason for the exception");
        e.finish();
        if (name == caseName) {
            b.allowed = std::int64_t(px);
            b.reason = reason;
        }
    }
    list.finish();
    root.finish();
    b.enabled = true;
    return b;
}

std::int64_t differingPixels(const io::Image8& a, const io::Image8& b) {
    if (a.width != b.width || a.height != b.height) return std::int64_t(a.width) * a.height + 1;
    std::int64_t n = 0;
    for (std::size_t p = 0; p + 3 < a.rgba.size(); p += 4)
        n += (a.rgba[p] != b.rgba[p] || a.rgba[p + 1] != b.rgba[p + 1] || a.rgba[p + 2] != b.rgba[p + 2] ||
              a.rgba[p + 3] != b.rgba[p + 3])
                 ? 1
                 : 0;
    return n;
}

class CaseRun {
public:
    CaseRun(const Options& o, const RegressionCase& c, BitStable bits) : o_(o), c_(c), bits_(std::move(bits)) {}

    bool run(Renderer& renderer) {
        const fs::path refPath = refsDir() / (c_.reference + ".png");
        bool ok = true;
        for (std::size_t k = 0; k < c_.variants.size(); ++k) {
            const CaseVariant& v = c_.variants[k];
            const std::string tag = c_.name + (v.label.empty() ? "" : "." + v.label);
            const std::string what = v.overrides.empty() ? "" : " " + v.overrides.dump();
            const auto t0 = std::chrono::steady_clock::now();
            removeStaleFailures(tag);
            const FrameStats st = renderer.render(v.scene, v.camera, c_.width, c_.height);
            const io::Image8 image = renderer.readImage();
            std::vector<float> floats = renderer.readFloat();
            corrupt(floats, o_.corruptFloat);
            const ValueCounts invalid = countInvalid(floats);
            std::printf("%s%s: %s %dx%d, %.1f ms GPU, %.1f ms total, bricks %lld/%lld occupied, float image: %lld "
                        "non-finite, %lld out-of-[0,1] values\n",
                        tag.c_str(), what.c_str(), std::string(renderModeName(v.scene.settings.mode)).c_str(),
                        c_.width, c_.height, st.gpuMs, msSince(t0), static_cast<long long>(st.occupiedBricks),
                        static_cast<long long>(st.bricks), static_cast<long long>(invalid.nonFinite),
                        static_cast<long long>(invalid.outOfRange));
            if (invalid.first >= 0) {
                const std::size_t i = std::size_t(invalid.first), p = i / 4;
                std::printf("FAIL %s: the rendered float image holds invalid values; first at pixel (%d, %d) channel "
                            "%c = %g\n",
                            tag.c_str(), int(p % std::size_t(c_.width)), int(p / std::size_t(c_.width)), "RGBA"[i % 4],
                            double(floats[i]));
            }

            if (o_.update && k == 0) updateReference(refPath, image);
            ok = compareWithReference(tag, refPath, image, invalid) && ok;
            if (c_.oracle) ok = compareWithOracle(tag, v, floats) && ok;
        }
        return ok;
    }

private:
    fs::path refsDir() const {
        return o_.refs.empty() ? fs::absolute(c_.file).parent_path().parent_path() / "refs" : fs::path(o_.refs);
    }

    // The reference, or nullopt (with the reason) when it is missing or not a readable PNG.
    static std::optional<io::Image8> readReference(const fs::path& refPath, std::string& why) {
        if (!fs::exists(refPath)) {
            why = "no reference image " + refPath.string();
            return std::nullopt;
        }
        try {
            return io::readPng(refPath);
        } catch (const std::exception& e) {
            why = "cannot read reference image " + refPath.string() + ": " + e.what();
            return std::nullopt;
        }
    }

    void updateReference(const fs::path& refPath, const io::Image8& image) {
        std::string why;
        const std::optional<io::Image8> old = readReference(refPath, why);
        if (old && sameImage(*old, image)) {
            std::printf("  reference %s unchanged\n", refPath.string().c_str());
            return;
        }
        if (!old && fs::exists(refPath)) std::printf("  replacing it: %s\n", why.c_str());
        fs::create_directories(refPath.parent_path());
        io::writePng(refPath, image);
        std::printf("  reference %s written — review it (git diff / an image viewer) before committing\n",
                    refPath.string().c_str());
    }

    void removeStaleFailures(const std::string& tag) const {
        for (const char* suffix : kFailureSuffixes) {
            const fs::path p = fs::path(o_.out) / (tag + "." + suffix + ".png");
            std::error_code ec;
            if (fs::remove(p, ec)) std::printf("  removed stale %s\n", p.string().c_str());
            if (ec) throw std::runtime_error("cannot remove stale " + p.string() + ": " + ec.message());
        }
    }

    void writeFailure(const std::string& tag, const std::string& suffix, const io::Image8& img) const {
        fs::create_directories(o_.out);
        const fs::path p = fs::path(o_.out) / (tag + "." + suffix + ".png");
        io::writePng(p, img);
        std::printf("  wrote %s\n", p.string().c_str());
    }

    bool compareWithReference(const std::string& tag, const fs::path& refPath, const io::Image8& image,
                              const ValueCounts& invalid) {
        std::string why;
        const std::optional<io::Image8> maybeRef = readReference(refPath, why);
        if (!maybeRef) {
            std::printf("FAIL %s: %s\n  create it with: %s\n", tag.c_str(), why.c_str(), updateCommand(o_).c_str());
            writeFailure(tag, "rendered", image);
            return false;
        }
        const io::Image8& ref = *maybeRef;
        const LevelImage a = levels(image), b = levels(ref);
        CompareStats s = compare(a, b, c_.tolerance.threshold);
        addInvalid(s, invalid); // the 8-bit readback clamped them away
        if (passes(s, c_.tolerance)) {
            std::printf("  reference: ok, %s; tolerance %s\n", describe(s, c_.tolerance.threshold).c_str(),
                        describe(c_.tolerance).c_str());
            return checkBitStable(tag, refPath, image, ref);
        }
        CompareStats pixelsOnly = s;
        pixelsOnly.nonFinite = pixelsOnly.outOfRange = 0;
        const char* verdict = passes(pixelsOnly, c_.tolerance) ? "invalid float image, although its 8-bit image matches"
                                                                : "differs from";
        std::printf("FAIL %s: %s %s: %s%s; tolerance %s\n", tag.c_str(), verdict, refPath.string().c_str(),
                    describe(s, c_.tolerance.threshold).c_str(),
                    s.sizeMismatch ? (" (rendered " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                      ", reference " + std::to_string(ref.width) + "x" + std::to_string(ref.height) + ")")
                                         .c_str()
                                   : "",
                    describe(c_.tolerance).c_str());
        writeFailure(tag, "rendered", image);
        writeFailure(tag, "reference", ref);
        writeFailure(tag, "diff", diffImage(a, b, kDiffGain));
        std::printf("  if the change is intended: %s\n", updateCommand(o_).c_str());
        return false;
    }

    // After the tolerance passed: on llvmpipe the image must equal the reference (or stay within
    // the case's named exception).
    bool checkBitStable(const std::string& tag, const fs::path& refPath, const io::Image8& image,
                        const io::Image8& ref) {
        if (o_.bitstable.empty()) return true;
        if (!bits_.enabled) {
            std::printf("  bit-stable check not run: %s\n", bits_.why.c_str());
            return true;
        }
        const std::int64_t n = differingPixels(image, ref);
        const std::string allowance =
            bits_.reason.empty() ? std::string("0 px") : std::to_string(bits_.allowed) + " px: " + bits_.reason;
        if (n <= bits_.allowed) {
            std::printf("  bit-stable: %lld px differ from the reference (allowed %s)\n", static_cast<long long>(n),
                        allowance.c_str());
            return true;
        }
        std::printf("FAIL %s: %lld px differ from %s although llvmpipe is bit-stable (allowed %s); the reference is "
                    "stale or the renderer changed: find the cause before regenerating (README.md)\n",
                    tag.c_str(), static_cast<long long>(n), refPath.string().c_str(), allowance.c_str());
        writeFailure(tag, "rendered", image);
        writeFailure(tag, "reference", ref);
        writeFailure(tag, "diff", diffImage(levels(image), levels(ref), kDiffGain));
        return false;
    }

    // Pixels over 0.5, 1, 2, 4 and 8 levels: the measured agreement (tolerances.json's oracle presets).
    static std::string histogram(const LevelImage& a, const LevelImage& b) {
        std::string out = "over";
        for (double t : {0.5, 1.0, 2.0, 4.0, 8.0})
            out += " " + std::to_string(compare(a, b, t).pixelsOver) + "@" + (t < 1 ? std::string("0.5") : std::to_string(int(t)));
        return out;
    }

    bool compareWithOracle(const std::string& tag, const CaseVariant& v, const std::vector<float>& gpu) {
        const auto t0 = std::chrono::steady_clock::now();
        // `full` has its own whole-image oracle (brute-force positions); the fragment modes ReferenceRenderer.
        const std::vector<float> cpu =
            v.scene.settings.mode == RenderMode::Full
                ? oracle::renderFullData(v.scene, v.camera, c_.width, c_.height)
                : ReferenceRenderer(v.scene).render(v.camera, c_.width, c_.height);
        const LevelImage a = levels(gpu, c_.width, c_.height), b = levels(cpu, c_.width, c_.height);
        const CompareStats s = compare(a, b, c_.oracleTolerance.threshold);
        if (passes(s, c_.oracleTolerance)) {
            std::printf("  oracle: ok, %s; %s; tolerance %s (%.0f ms)\n", describe(s, c_.oracleTolerance.threshold).c_str(),
                        histogram(a, b).c_str(), describe(c_.oracleTolerance).c_str(), msSince(t0));
            return true;
        }
        std::printf("FAIL %s: differs from the CPU oracle: %s; %s; tolerance %s\n", tag.c_str(),
                    describe(s, c_.oracleTolerance.threshold).c_str(), histogram(a, b).c_str(),
                    describe(c_.oracleTolerance).c_str());
        if (s.worstX >= 0 && !s.sizeMismatch) {
            const std::size_t i = 4 * (std::size_t(s.worstY) * std::size_t(c_.width) + std::size_t(s.worstX));
            std::printf("  worst pixel (%d, %d): GPU (%.5f %.5f %.5f %.5f) oracle (%.5f %.5f %.5f %.5f)\n", s.worstX,
                        s.worstY, gpu[i], gpu[i + 1], gpu[i + 2], gpu[i + 3], cpu[i], cpu[i + 1], cpu[i + 2],
                        cpu[i + 3]);
        }
        writeFailure(tag, "rendered", toImage8(gpu, c_.width, c_.height));
        writeFailure(tag, "oracle", toImage8(cpu, c_.width, c_.height));
        writeFailure(tag, "oracle-diff", diffImage(a, b, kDiffGain));
        return false;
    }

    const Options& o_;
    const RegressionCase& c_;
    BitStable bits_;
};

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"mvr render regression: render a case and compare it with its reference image"};
    Options o;
    app.add_option("--case", o.casePath, "case JSON (tests/render/cases/<name>.json)")->required();
    app.add_option("--backend", o.backend, "GL backend osmesa|egl")->required();
    app.add_option("--out", o.out, "folder for rendered/reference/diff images of a failure")->required();
    app.add_flag("--update", o.update, "rewrite the reference image from this rendering");
    app.add_option("--refs", o.refs, "reference folder (default: <case folder>/../refs)");
    app.add_option("--tolerances", o.tolerances, "tolerance presets (default: <case folder>/../tolerances.json)");
    app.add_option("--bitstable", o.bitstable,
                   "on llvmpipe, also require the image to equal its reference but for the exceptions in FILE "
                   "(tests/render/bitstable.json)");
    // Harness self-tests only (tests/render/CMakeLists.txt): not shown in --help.
    app.add_option("--selftest-corrupt-float", o.corruptFloat, "write an invalid value into the float image")
        ->check(CLI::IsMember({"nan", "inf", "range"}))
        ->group("");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        const fs::path casePath = fs::absolute(o.casePath);
        const fs::path tolPath =
            o.tolerances.empty() ? casePath.parent_path().parent_path() / "tolerances.json" : fs::path(o.tolerances);
        const RegressionCase c = loadCase(casePath, loadTolerancePresets(tolPath));
        auto ctx = HeadlessContext::create(parseGlBackend(o.backend));
        std::printf("case %s%s%s on %s\n", c.name.c_str(), c.description.empty() ? "" : ": ",
                    c.description.c_str(), ctx->description().c_str());
        Renderer renderer(ctx->limits());
        const bool ok = CaseRun(o, c, loadBitStable(o.bitstable, c.name, ctx->description())).run(renderer);
        std::printf("%s %s (%s)\n", ok ? "PASS" : "FAIL", c.name.c_str(), o.backend.c_str());
        return ok ? 0 : 1;
    } catch (const InputError& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 2;
    } catch (const std::invalid_argument& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 3;
    }
}
