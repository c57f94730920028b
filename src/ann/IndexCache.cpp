#include "ann/IndexCache.h"

#include "ann/ContentHash.h"
#include "ann/IndexFile.h"
#include "ann/NeighborIndexFactory.h"
#include "core/io/TemporaryFiles.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <set>
#include <sstream>
#include <system_error>

namespace mvr::ann {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string hex16(std::uint64_t v) {
    char buf[17];
    std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
    return buf;
}

// Temporaries that a killed process left in the cache folder ("<name>.tmp-<pid>-<n>", from
// NeighborIndex::save before its rename): removed when their process is gone from this machine and
// no writer holds their lock (io::TemporaryFileGuard; a writer of another machine sharing the
// folder holds it, so its unknown pid does not matter). Returns how many were removed.
int sweepStaleTemporaries(const std::filesystem::path& folder) { return io::sweepDeadTemporaries(folder, ""); }

// An unusable cache folder or a failed save is said once per folder and process on stderr (the
// note and the log carry it every time): otherwise every run silently rebuilds.
void warnOnce(const std::filesystem::path& folder, const std::string& why) {
    static std::mutex m;
    static std::set<std::string> said;
    std::lock_guard<std::mutex> lock(m);
    if (!said.insert(folder.string()).second) return;
    std::fprintf(stderr, "mvr: warning: the index cache in %s is not written (%s); the index is rebuilt on every run "
                         "(set full_data.index_cache or XDG_CACHE_HOME to a writable folder)\n",
                 folder.string().c_str(), why.c_str());
    std::fflush(stderr);
}

} // namespace

std::string IndexCacheResult::describe() const {
    std::ostringstream s;
    s.precision(3);
    s << "ann index " << (index ? index->name() : std::string("<none>")) << ": ";
    if (fromMemory)
        s << "reused from memory";
    else if (loaded)
        s << "loaded from " << file.string() << " in " << loadSeconds << " s";
    else
        s << "built in " << buildSeconds << " s" << (saved ? ", saved to " + file.string() : std::string(", not saved"));
    if (source && subsample.active())
        s << "; subsample " << subsample.describe() << ": " << source->uniqueCount() << " of "
          << source->fullUniqueCount() << " unique points (chosen in " << subsampleSeconds << " s)";
    else if (source)
        s << "; " << source->uniqueCount() << " unique of " << source->keptCount() << " voxels ("
          << source->duplicatesRemoved() << " duplicates, " << source->maskedCount() << " masked)";
    s << "; key " << hex16(key);
    if (!note.empty()) s << "; " << note;
    return s.str();
}

std::filesystem::path IndexCache::defaultFolder() {
    // XDG Base Directory spec: a relative XDG_CACHE_HOME is invalid and must be ignored.
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg && std::filesystem::path(xdg).is_absolute())
        return std::filesystem::path(xdg) / "mvr" / "index";
    if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "mvr" / "index";
    return std::filesystem::temp_directory_path() / "mvr-cache" / "index";
}

std::filesystem::path IndexCache::folderFor(const FullDataParams& params) {
    return params.indexCache.empty() ? defaultFolder() : std::filesystem::path(params.indexCache);
}

bool IndexCache::isCached(AnnBackend backend) {
    return backend != AnnBackend::Exact && backend != AnnBackend::FaissFlat && backend != AnnBackend::KdTree;
}

std::string IndexCache::fileName(AnnBackend backend, std::uint64_t key) {
    return std::string(annBackendName(backend)) + "-" + hex16(key) + ".mvrann";
}

std::string IndexCache::subsampleIdentity(const FullDataParams& params, const Volume& volume) {
    const IndexSubsample s = effectiveSubsample(params, volume.voxelCount() - volume.maskedCount());
    if (s == IndexSubsample::Off) return "off";
    return std::string(indexSubsampleName(s)) + ":" + std::to_string(params.indexSubsampleFraction);
}

std::uint64_t IndexCache::key(const Volume& volume, const VoxelIndexSource& source, const NeighborIndex& index,
                              const SubsamplePlan& subsample) {
    ContentHash h;
    h.addString("mvr::ann::IndexCache");
    h.add(kKeyVersion);
    h.add(IndexFileHeader::kFormatVersion);
    h.addString(annBackendName(index.backend()));
    h.addString(index.buildParams());
    h.add(std::int64_t(volume.width()));
    h.add(std::int64_t(volume.height()));
    h.add(std::int64_t(volume.depth()));
    h.add(std::int64_t(volume.dims()));
    h.update(volume.values().data(), volume.values().size() * sizeof(float));
    h.add(std::uint8_t(volume.hasMask()));
    h.update(volume.mask().data(), volume.mask().size());
    source.hashInto(h);
    if (subsample.active()) h.addString("subsample " + subsample.describe()); // absent: the keys of before
    return h.digest();
}

std::shared_ptr<NeighborIndex> IndexCache::getOrBuild(const Volume& volume, const FullDataParams& params,
                                                      const ProgressFn& progress) {
    return lookup(volume, params, progress).index;
}

IndexCacheResult IndexCache::lookup(const Volume& volume, const FullDataParams& params, const ProgressFn& progress) {
    std::unique_ptr<NeighborIndex> fresh = makeNeighborIndex(params); // validates the parameters
    const std::string buildParams = fresh->buildParams();
    const SearchParams search = SearchParams::from(params);
    const std::string subsampleId = subsampleIdentity(params, volume);

    // Same Volume revision (values and mask cannot change without a new revision) and same build:
    // nothing on disk can be better than what we hold.
    if (last_.result.index && last_.revision == volume.revision() && last_.backend == params.backend &&
        last_.buildParams == buildParams && last_.subsample == subsampleId) {
        IndexCacheResult r = last_.result;
        r.loaded = true;
        r.fromMemory = true;
        r.saved = false;
        r.note.clear();
        r.index->setSearchParams(search);
        log(r.describe());
        return r;
    }

    IndexCacheResult r;
    auto t0 = std::chrono::steady_clock::now();
    auto source = std::make_shared<VoxelIndexSource>(VoxelIndexSource::fromVolume(volume, progress, params.threads));
    r.source = source;
    r.dedupSeconds = secondsSince(t0);
    r.subsample = planSubsample(params, source->uniqueCount());

    t0 = std::chrono::steady_clock::now();
    if (progress) progress(0.0, "hash");
    r.key = key(volume, *source, *fresh, r.subsample);
    if (progress) progress(1.0, "hash");
    r.hashSeconds = secondsSince(t0);

    bool folderOk = false;
    if (isCached(params.backend)) {
        const std::filesystem::path folder = folderFor(params);
        std::error_code ec;
        std::filesystem::create_directories(folder, ec);
        if (ec || !std::filesystem::is_directory(folder)) {
            r.note = "cache folder " + folder.string() + " unusable: " + (ec ? ec.message() : "not a directory");
            warnOnce(folder, "unusable folder: " + (ec ? ec.message() : std::string("not a directory")));
        } else {
            folderOk = true;
            r.file = folder / fileName(params.backend, r.key);
            if (const int n = sweepStaleTemporaries(folder); n > 0)
                r.note = "removed " + std::to_string(n) + " temporary file(s) of killed processes";
        }
    } else {
        r.note = "not cached: " + std::string(annBackendName(params.backend)) + " builds by copying the data";
    }

    // Try the file. Every check failure is a reason to rebuild, never to use the file.
    if (folderOk && std::filesystem::exists(r.file)) {
        t0 = std::chrono::steady_clock::now();
        try {
            if (progress) progress(0.0, "load");
            const IndexFileHeader h = IndexFile::peek(r.file);
            const bool nOk = r.subsample.active() ? h.n >= 1 && h.n <= r.subsample.points : h.n == source->uniqueCount();
            if (h.key != r.key || h.backend != params.backend || h.params != buildParams || !nOk || h.d != volume.dims())
                throw std::runtime_error("header does not match this dataset/parameters");
            fresh->load(r.file);
            if (r.subsample.active()) { // the file's labels say which groups it holds
                std::vector<std::int64_t> groups;
                groups.reserve(fresh->labels().size());
                for (const std::int64_t label : fresh->labels()) {
                    groups.push_back(source->groupOf(label));
                    if (groups.back() < 0) throw std::runtime_error("labels do not match this dataset");
                }
                try {
                    r.source = std::make_shared<VoxelIndexSource>(source->subset(groups));
                } catch (const std::invalid_argument&) {
                    throw std::runtime_error("labels do not match this dataset");
                }
            } else if (fresh->labels() != source->representatives()) {
                throw std::runtime_error("labels do not match this dataset");
            }
            fresh->setSearchParams(search);
            if (progress) progress(1.0, "load");
            r.loadSeconds = secondsSince(t0);
            r.loaded = true;
        } catch (const Cancelled&) {
            throw;
        } catch (const std::exception& e) {
            r.note = "rejected cache file (" + std::string(e.what()) + "), rebuilding";
            log(r.note);
            fresh = makeNeighborIndex(params); // a failed load may have left nothing usable
            r.source = source;
        }
    }

    if (!r.loaded) {
        t0 = std::chrono::steady_clock::now();
        if (r.subsample.active()) {
            std::vector<float> unique = source->gatherUnique(volume, params.threads);
            const auto ts = std::chrono::steady_clock::now();
            auto chosen = std::make_shared<VoxelIndexSource>(
                source->subset(chooseSubsample(unique.data(), source->uniqueCount(), volume.dims(), r.subsample, progress)));
            r.subsampleSeconds = secondsSince(ts);
            r.source = chosen;
            unique = {};
        }
        // The representatives' rows of the volume itself (its file mapping, K8 in
        // docs/decisions.md): no gathered copy of the unique vectors where the backend keeps its own.
        fresh->buildRows(volume.values().data(), r.source->representatives(), volume.dims(),
                         r.source->representatives(), progress);
        fresh->setSearchParams(search);
        r.buildSeconds = secondsSince(t0);
        if (folderOk) {
            t0 = std::chrono::steady_clock::now();
            try {
                if (progress) progress(0.0, "save");
                fresh->save(r.file, r.key);
                if (progress) progress(1.0, "save");
                r.saved = true;
            } catch (const Cancelled&) {
                throw;
            } catch (const std::exception& e) {
                const std::string why = "could not save the index (" + std::string(e.what()) + ")";
                r.note = r.note.empty() ? why : r.note + "; " + why;
                log(why);
                warnOnce(r.file.parent_path(), why);
            }
            r.saveSeconds = secondsSince(t0);
        }
    }

    r.index = std::shared_ptr<NeighborIndex>(std::move(fresh));
    last_ = Last{volume.revision(), params.backend, buildParams, subsampleId, r};
    log(r.describe());
    return r;
}

} // namespace mvr::ann
