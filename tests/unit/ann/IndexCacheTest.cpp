#include "AnnTestData.h"
#include "ann/IndexCache.h"
#include "ann/IndexFile.h"
#include "ann/NeighborIndexFactory.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <set>

namespace mvr::ann {
namespace {

using namespace test;

// 16×16×12 voxels, D = 8, clustered values, a zero background slab, seeded.
Volume makeVolume(std::uint64_t seed) {
    const VolumeSize size{16, 16, 12};
    const int d = 8;
    auto x = clusteredPoints(size.voxels(), d, 6, seed);
    for (std::int64_t v = 0; v < 16 * 16 * 2; ++v)
        for (int k = 0; k < d; ++k) x[std::size_t(v) * d + k] = 0.f;
    return Volume(size, d, std::move(x));
}

FullDataParams cacheParams(const TempDir& dir, AnnBackend backend = AnnBackend::Hnsw) {
    FullDataParams p;
    p.backend = backend;
    p.M = 12;
    p.efConstruction = 60;
    p.ef = 48;
    p.nlist = 16;
    p.nprobe = 16;
    p.threads = 1;
    p.indexCache = dir.path().string();
    return p;
}

std::vector<float> voxelQueries(const Volume& vol, std::int64_t nq, std::uint64_t seed) {
    return interpolatedQueries(std::vector<float>(vol.values().begin(), vol.values().end()), vol.dims(), nq, seed);
}

// Ground truth over the same unique points with the same labels.
Knn exactFor(const Volume& vol, const std::vector<float>& q, int k) {
    const VoxelIndexSource s = VoxelIndexSource::fromVolume(vol);
    const auto u = s.gatherUnique(vol);
    ExactIndex exact;
    exact.build(u.data(), s.uniqueCount(), vol.dims(), s.representatives());
    return search(exact, q, k);
}

void overwrite(const std::filesystem::path& file, const std::string& bytes) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string readAll(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(IndexCache, SameDataIsLoadedNotRebuilt) {
    TempDir dir;
    const Volume vol = makeVolume(1);
    const auto params = cacheParams(dir);
    const auto q = voxelQueries(vol, 300, 2);

    IndexCache first;
    const IndexCacheResult built = first.lookup(vol, params);
    EXPECT_FALSE(built.loaded);
    EXPECT_TRUE(built.saved) << built.note;
    EXPECT_TRUE(std::filesystem::exists(built.file));
    EXPECT_NE(built.file.filename().string().find(IndexCache::fileName(AnnBackend::Hnsw, built.key)), std::string::npos);
    EXPECT_EQ(built.source->duplicatesRemoved(), 16 * 16 * 2 - 1);
    EXPECT_EQ(built.index->size(), built.source->uniqueCount());

    std::vector<std::string> log;
    IndexCache second; // a new process, in effect: no in-memory reuse
    second.setLog([&](const std::string& s) { log.push_back(s); });
    const IndexCacheResult loaded = second.lookup(vol, params);
    EXPECT_TRUE(loaded.loaded);
    EXPECT_FALSE(loaded.fromMemory);
    EXPECT_EQ(loaded.key, built.key);
    EXPECT_EQ(loaded.buildSeconds, 0.0);
    EXPECT_EQ(loaded.index->searchParams().ef, 48);
    EXPECT_EQ(search(*loaded.index, q, 6).labels, search(*built.index, q, 6).labels);
    ASSERT_FALSE(log.empty());
    EXPECT_NE(log.back().find("loaded from"), std::string::npos) << log.back();

    // The same cache object reuses its result without touching the disk.
    const IndexCacheResult again = second.lookup(vol, params);
    EXPECT_TRUE(again.fromMemory);
    EXPECT_EQ(again.index, loaded.index);
    EXPECT_EQ(second.getOrBuild(vol, params), loaded.index);
}

// docs/decisions.md D8: the reference keyed its file by M, efC, D and N only.
TEST(IndexCache, DifferentDatasetWithTheSameShapeIsRebuilt) {
    TempDir dir;
    const Volume a = makeVolume(1), b = makeVolume(2);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.dims(), b.dims());
    const auto params = cacheParams(dir);
    IndexCache cache;
    const IndexCacheResult ra = cache.lookup(a, params);
    const IndexCacheResult rb = cache.lookup(b, params);
    EXPECT_NE(ra.key, rb.key);
    EXPECT_NE(ra.file, rb.file);
    EXPECT_FALSE(rb.loaded);
    // b's index answers with b's neighbours.
    const auto q = voxelQueries(b, 300, 3);
    EXPECT_GE(recall(exactFor(b, q, 5), search(*rb.index, q, 5), 5), 0.95);
    // The same values with a different mask are a different dataset too.
    Volume c = makeVolume(1);
    std::vector<std::uint8_t> mask(std::size_t(c.voxelCount()), 0);
    mask[2000] = 1;
    c.setMask(mask);
    const IndexCacheResult rc = cache.lookup(c, params);
    EXPECT_NE(rc.key, ra.key);
    EXPECT_FALSE(rc.loaded);
}

TEST(IndexCache, AStaleFileUnderTheRightNameIsRejected) {
    TempDir dir;
    const Volume a = makeVolume(1), b = makeVolume(2);
    const auto params = cacheParams(dir);
    IndexCache cache;
    const IndexCacheResult ra = cache.lookup(a, params);
    const IndexCacheResult rb = cache.lookup(b, params);
    // Put a's file where b's belongs (as a cache keyed by shape alone would have).
    std::filesystem::copy_file(ra.file, rb.file, std::filesystem::copy_options::overwrite_existing);
    IndexCache fresh;
    const IndexCacheResult again = fresh.lookup(b, params);
    EXPECT_FALSE(again.loaded);
    EXPECT_NE(again.note.find("rejected"), std::string::npos) << again.note;
    EXPECT_EQ(IndexFile::peek(rb.file).key, rb.key); // overwritten with the right index
}

TEST(IndexCache, CorruptOrTruncatedFilesAreRebuiltAndResultsStayCorrect) {
    TempDir dir;
    const Volume vol = makeVolume(4);
    const auto params = cacheParams(dir);
    const auto q = voxelQueries(vol, 300, 5);
    const Knn truth = exactFor(vol, q, 5);
    const IndexCacheResult original = IndexCache().lookup(vol, params);
    const std::string bytes = readAll(original.file);
    const std::vector<std::string> damaged = {
        bytes.substr(0, bytes.size() / 2),                   // truncated payload
        bytes.substr(0, 30),                                 // truncated header
        std::string(),                                       // empty file
        [&] { std::string s = bytes; s[s.size() / 3] ^= 0x10; return s; }(), // flipped bit in the payload
        [&] { std::string s = bytes; s[12] ^= 0x01; return s; }(),           // flipped bit in the header
        std::string(bytes.size(), 'x'),                      // garbage
    };
    for (std::size_t i = 0; i < damaged.size(); ++i) {
        overwrite(original.file, damaged[i]);
        IndexCache cache;
        const IndexCacheResult r = cache.lookup(vol, params);
        EXPECT_FALSE(r.loaded) << "case " << i;
        EXPECT_TRUE(r.saved) << "case " << i << ": " << r.note;
        EXPECT_GE(recall(truth, search(*r.index, q, 5), 5), 0.95) << "case " << i;
        // The rewritten file is whole again and loads.
        const IndexCacheResult next = IndexCache().lookup(vol, params);
        EXPECT_TRUE(next.loaded) << "case " << i << ": " << next.note;
    }
}

TEST(IndexCache, KeyCoversBuildParametersButNotSearchParameters) {
    TempDir dir;
    const Volume vol = makeVolume(6);
    const VoxelIndexSource s = VoxelIndexSource::fromVolume(vol);
    auto keyOf = [&](const FullDataParams& p) { return IndexCache::key(vol, s, *makeNeighborIndex(p)); };
    const FullDataParams base = cacheParams(dir);
    const std::uint64_t k0 = keyOf(base);
    auto changed = [&](auto edit) {
        FullDataParams p = base;
        edit(p);
        return keyOf(p);
    };
    EXPECT_NE(changed([](FullDataParams& p) { p.M = 16; }), k0);
    EXPECT_NE(changed([](FullDataParams& p) { p.efConstruction = 61; }), k0);
    EXPECT_NE(changed([](FullDataParams& p) { p.backend = AnnBackend::FaissHnsw; }), k0);
    EXPECT_EQ(changed([](FullDataParams& p) { p.ef = 200; }), k0);
    // Threads 0 and 1 are the same serial build; an explicit threaded HNSW build is not
    // reproducible, so its key differs (issue 21 finding 7: an honest key).
    EXPECT_EQ(changed([](FullDataParams& p) { p.threads = 0; }), k0);
    EXPECT_NE(changed([](FullDataParams& p) { p.threads = 2; }), k0);
    EXPECT_EQ(changed([](FullDataParams& p) { p.k = 3; }), k0);
    FullDataParams ivf = base;
    ivf.backend = AnnBackend::FaissIvf;
    const std::uint64_t kIvf = keyOf(ivf);
    ivf.nlist = 32;
    EXPECT_NE(keyOf(ivf), kIvf);
    ivf.nprobe = 3;
    EXPECT_EQ(keyOf(ivf), IndexCache::key(vol, s, *makeNeighborIndex([&] { auto p = ivf; p.nprobe = 16; return p; }())));

    // A parameter change builds a second file next to the first; both stay valid.
    IndexCache cache;
    const IndexCacheResult r1 = cache.lookup(vol, base);
    FullDataParams other = base;
    other.M = 16;
    const IndexCacheResult r2 = cache.lookup(vol, other);
    EXPECT_FALSE(r2.loaded);
    EXPECT_NE(r1.file, r2.file);
    EXPECT_TRUE(IndexCache().lookup(vol, base).loaded);
    // A search-parameter change reuses the built index and applies the new value.
    FullDataParams moreEf = base;
    moreEf.ef = 99;
    const IndexCacheResult r3 = IndexCache().lookup(vol, moreEf);
    EXPECT_TRUE(r3.loaded);
    EXPECT_EQ(r3.index->searchParams().ef, 99);
}

TEST(IndexCache, EveryCachedBackendRoundTrips) {
    TempDir dir;
    const Volume vol = makeVolume(7);
    const auto q = voxelQueries(vol, 200, 8);
    for (AnnBackend b : {AnnBackend::Hnsw, AnnBackend::FaissIvf, AnnBackend::FaissHnsw, AnnBackend::Flann}) {
        const auto params = cacheParams(dir, b);
        const IndexCacheResult built = IndexCache().lookup(vol, params);
        const IndexCacheResult loaded = IndexCache().lookup(vol, params);
        EXPECT_FALSE(built.loaded) << annBackendName(b);
        EXPECT_TRUE(loaded.loaded) << annBackendName(b) << ": " << loaded.note;
        EXPECT_EQ(search(*loaded.index, q, 4).labels, search(*built.index, q, 4).labels) << annBackendName(b);
    }
    for (AnnBackend b : {AnnBackend::Exact, AnnBackend::FaissFlat}) {
        const IndexCacheResult r = IndexCache().lookup(vol, cacheParams(dir, b));
        EXPECT_FALSE(r.loaded);
        EXPECT_FALSE(r.saved);
        EXPECT_TRUE(r.file.empty());
    }
}

TEST(IndexCache, FolderIsCreatedAndAnUnusableFolderOnlyCostsTheCache) {
    TempDir dir;
    const Volume vol = makeVolume(9);
    FullDataParams p = cacheParams(dir);
    p.indexCache = (dir.path() / "a" / "b" / "c").string();
    const IndexCacheResult r = IndexCache().lookup(vol, p);
    EXPECT_TRUE(r.saved);
    EXPECT_TRUE(std::filesystem::is_directory(dir.path() / "a" / "b" / "c"));

    std::ofstream(dir.path() / "file") << "not a folder";
    p.indexCache = (dir.path() / "file").string();
    ::testing::internal::CaptureStderr();
    const IndexCacheResult bad = IndexCache().lookup(vol, p);
    const IndexCacheResult again = IndexCache().lookup(vol, p);
    const std::string said = ::testing::internal::GetCapturedStderr();
    EXPECT_FALSE(bad.saved);
    EXPECT_FALSE(bad.note.empty());
    ASSERT_TRUE(bad.index);
    EXPECT_EQ(bad.index->size(), bad.source->uniqueCount());
    EXPECT_FALSE(again.saved);
    // Issue 21 finding 6: said once on stderr (not silently skipped, not once per lookup).
    const std::string folder = (dir.path() / "file").string();
    const std::size_t first = said.find("index cache in " + folder + " is not written");
    EXPECT_NE(first, std::string::npos) << said;
    EXPECT_EQ(said.find("index cache in " + folder, first + 1), std::string::npos) << said;
}

TEST(IndexCache, AFailedSaveIsSaidOnce) {
    // A folder that exists but cannot be written (read-only: full disks fail the same path).
    TempDir dir;
    const Volume vol = makeVolume(10);
    FullDataParams p = cacheParams(dir);
    const std::filesystem::path ro = dir.path() / "ro";
    std::filesystem::create_directories(ro);
    p.indexCache = ro.string();
    if (::geteuid() == 0) {
        // Root writes read-only folders: /proc/self is a folder no one may create files in.
        p.indexCache = "/proc/self";
    } else {
        std::filesystem::permissions(ro, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    }
    ::testing::internal::CaptureStderr();
    const IndexCacheResult a = IndexCache().lookup(vol, p);
    const IndexCacheResult b = IndexCache().lookup(vol, p);
    const std::string said = ::testing::internal::GetCapturedStderr();
    std::filesystem::permissions(ro, std::filesystem::perms::owner_all);
    EXPECT_FALSE(a.saved);
    EXPECT_FALSE(b.saved);
    EXPECT_NE(a.note.find("could not save"), std::string::npos) << a.note;
    const std::size_t first = said.find("is not written");
    EXPECT_NE(first, std::string::npos) << said;
    EXPECT_EQ(said.find("is not written", first + 1), std::string::npos) << said;
}

class EnvGuard {
public:
    explicit EnvGuard(const char* name) : name_(name) {
        if (const char* v = std::getenv(name)) old_ = v;
    }
    ~EnvGuard() {
        if (old_)
            ::setenv(name_, old_->c_str(), 1);
        else
            ::unsetenv(name_);
    }

private:
    const char* name_;
    std::optional<std::string> old_;
};

TEST(IndexCache, AnUnusableTempFolderStillLoadsTheCachedHnswFile) {
    // hnswlib only loads from a named file; the verified payload used to be copied into $TMPDIR,
    // and a missing temp folder threw the good cache file away (rebuilt and rewritten every run).
    TempDir dir;
    const Volume vol = makeVolume(13);
    const FullDataParams p = cacheParams(dir);
    const IndexCacheResult built = IndexCache().lookup(vol, p);
    ASSERT_TRUE(built.saved) << built.note;
    const auto written = std::filesystem::last_write_time(built.file);
    EnvGuard guard("TMPDIR");
    ::setenv("TMPDIR", (dir.path() / "no-such-folder").c_str(), 1);
    const IndexCacheResult loaded = IndexCache().lookup(vol, p);
    EXPECT_TRUE(loaded.loaded) << loaded.note;
    EXPECT_EQ(std::filesystem::last_write_time(built.file), written);
    const auto q = voxelQueries(vol, 100, 3);
    EXPECT_EQ(search(*loaded.index, q, 4).labels, search(*built.index, q, 4).labels);
    // Saving stages nothing under a name either: the folder holds the index file only.
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
        ++files;
        EXPECT_EQ(e.path(), built.file);
    }
    EXPECT_EQ(files, 1);
}

TEST(IndexCache, TemporariesOfKilledProcessesAreSweptOthersKept) {
    TempDir dir;
    const Volume vol = makeVolume(14);
    const FullDataParams p = cacheParams(dir);
    // A pid that is certainly gone: a child that has exited and been reaped.
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ASSERT_GT(child, 0);
    int status = 0;
    ::waitpid(child, &status, 0);
    const std::string dead = std::to_string(child);
    const auto old = std::filesystem::file_time_type::clock::now() - std::chrono::hours(2);
    auto make = [&](const std::string& name, bool aged) {
        std::ofstream(dir.path() / name) << "partial";
        if (aged) std::filesystem::last_write_time(dir.path() / name, old);
        return dir.path() / name;
    };
    const auto stale = make("hnsw-0123456789abcdef.mvrann.tmp-" + dead + "-0", true);
    const auto staleCopy = make("hnsw-payload.tmp-" + dead + "-1", true);
    // Issue 21 finding 6: a fresh orphan (a signal during the write, then the next run at once)
    // was kept for an hour; it goes at the next start now, its writer's pid being gone and its lock free.
    const auto recent = make("hnsw-0123456789abcdef.mvrann.tmp-" + dead + "-2", false);
    // A writer of another machine sharing the folder (its pid means nothing here) holds the lock.
    const auto locked = make("hnsw-0123456789abcdef.mvrann.tmp-" + dead + "-4", false);
    const int lockFd = ::open(locked.c_str(), O_RDONLY);
    ASSERT_GE(lockFd, 0);
    ASSERT_EQ(::flock(lockFd, LOCK_EX), 0);
    const auto alive = make("hnsw-0123456789abcdef.mvrann.tmp-" + std::to_string(::getppid()) + "-3", true);
    const auto user = make("notes.txt", true);
    const IndexCacheResult r = IndexCache().lookup(vol, p);
    ::close(lockFd);
    EXPECT_FALSE(std::filesystem::exists(stale));
    EXPECT_FALSE(std::filesystem::exists(staleCopy));
    EXPECT_FALSE(std::filesystem::exists(recent));
    EXPECT_TRUE(std::filesystem::exists(locked));
    EXPECT_TRUE(std::filesystem::exists(alive));
    EXPECT_TRUE(std::filesystem::exists(user));
    EXPECT_TRUE(r.saved) << r.note;
    long pid = 0;
    EXPECT_TRUE(IndexFile::parseTemporary("x.mvrann.tmp-42-7", pid));
    EXPECT_EQ(pid, 42);
    EXPECT_FALSE(IndexFile::parseTemporary("x.mvrann.tmp-42", pid));
    EXPECT_FALSE(IndexFile::parseTemporary("x.mvrann.tmp-4a-7", pid));
    EXPECT_FALSE(IndexFile::parseTemporary("x.mvrann", pid));
}

TEST(IndexCache, DefaultFolderFollowsXdgThenHome) {
    EnvGuard xdg("XDG_CACHE_HOME"), home("HOME");
    ::setenv("XDG_CACHE_HOME", "/some/cache", 1);
    EXPECT_EQ(IndexCache::defaultFolder(), std::filesystem::path("/some/cache/mvr/index"));
    ::setenv("XDG_CACHE_HOME", "relative/ignored", 1);
    ::setenv("HOME", "/home/someone", 1);
    EXPECT_EQ(IndexCache::defaultFolder(), std::filesystem::path("/home/someone/.cache/mvr/index"));
    ::unsetenv("XDG_CACHE_HOME");
    EXPECT_EQ(IndexCache::defaultFolder(), std::filesystem::path("/home/someone/.cache/mvr/index"));
    FullDataParams p;
    EXPECT_EQ(IndexCache::folderFor(p), IndexCache::defaultFolder());
    p.indexCache = "/elsewhere";
    EXPECT_EQ(IndexCache::folderFor(p), std::filesystem::path("/elsewhere"));
}

TEST(IndexCache, ReportsProgressStages) {
    TempDir dir;
    const Volume vol = makeVolume(10);
    std::set<std::string> stages;
    IndexCache().lookup(vol, cacheParams(dir), [&](double, const std::string& s) { stages.insert(s); });
    for (const char* s : {"dedup-hash", "dedup-merge", "hash", "add", "save"}) EXPECT_TRUE(stages.count(s)) << s;
    stages.clear();
    IndexCache().lookup(vol, cacheParams(dir), [&](double, const std::string& s) { stages.insert(s); });
    EXPECT_TRUE(stages.count("load"));
    EXPECT_FALSE(stages.count("add"));
}

} // namespace
} // namespace mvr::ann
