// `mvr phantom --out DIR [--size N] [--dims D] [--seed S]`: the deterministic synthetic scene.
//
// --size and --dims are checked together before anything is allocated: N³·D·4 bytes of voxel
// values must fit under cli::phantomByteLimit() (64 GiB or the machine's memory). --seed is a whole
// number in [0, 2^64 − 1]; a larger one is an error, not clamped.
#include "CliCommon.h"
#include "Commands.h"

#include "core/Phantom.h"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>
#include <system_error>

namespace mvr::cli {

Action addPhantomCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("phantom", "Write the deterministic synthetic phantom scene into a folder");
    struct Opts {
        std::string out, seed = "1";
        PhantomParams p;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--out", o->out, "output folder (scene.json, volume.nrrd, embedding.npy, mask.npy, labels.npy)")
        ->required();
    cmd->add_option("--size", o->p.size, "volume extent N (N³ voxels)")->check(CLI::Range(1, 1024))->capture_default_str();
    cmd->add_option("--dims", o->p.dims, "values per voxel D")->check(CLI::Range(1, 4096))->capture_default_str();
    cmd->add_option("--seed", o->seed, "random seed, a whole number in [0, 2^64 - 1]")
        ->check(
            [](const std::string& t) -> std::string {
                std::uint64_t v = 0;
                const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
                if (t.empty() || ec != std::errc() || end != t.data() + t.size())
                    return "expected a whole number in [0, " +
                           std::to_string(std::numeric_limits<std::uint64_t>::max()) + "], got '" + t + "'";
                return {};
            },
            "UINT64")
        ->capture_default_str();
    return [o]() {
        // Checked by the option's validator; from_chars again only to convert.
        (void)std::from_chars(o->seed.data(), o->seed.data() + o->seed.size(), o->p.seed);
        checkPhantomBytes(o->p.size, o->p.dims, "--size/--dims");
        const auto t0 = std::chrono::steady_clock::now();
        // Generated in two passes (values, then embedding) and never loaded back: the peak is about
        // the volume's bytes, not volume + embedding + a loaded copy.
        const PhantomWritten w = writePhantomInPasses(o->p, o->out);
        const Scene& s = w.scene;
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::printf("phantom %s: %d³ voxels × %d values, %lld background voxels masked, %d TF regions, written to %s "
                    "in %.0f ms\n",
                    s.name.c_str(), o->p.size, o->p.dims, static_cast<long long>(w.masked), s.tf.regionCount(),
                    o->out.c_str(), ms);
        std::printf("structures: ");
        for (int k = 0; k < kPhantomClusters; ++k)
            std::printf("%s%s %lld", k ? ", " : "", std::string(phantomLabelName(PhantomLabel(k))).c_str(),
                        static_cast<long long>(w.labelCounts[std::size_t(k)]));
        std::printf(" voxels\n");
        return 0;
    };
}

} // namespace mvr::cli
