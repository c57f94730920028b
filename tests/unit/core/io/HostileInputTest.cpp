// Issue 21's findings 1–4 (hostile input): each input here crashed, hung or was misreported before
// its fix. The files are under tests/regress (README there); FIFOs, folders, symlink loops and
// unreadable files are made here.
#include "IoTestUtil.h"

#include "core/Phantom.h"
#include "core/Scene.h"
#include "core/io/AtomicFile.h"
#include "core/io/NiftiFormat.h"
#include "core/io/NrrdFormat.h"
#include "core/io/VolumeIO.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <future>

namespace mvr::io::test {
namespace {

const fs::path kRegress = fs::path(MVR_SOURCE_DIR) / "tests" / "regress";

using HostileInputTest = IoTest;

// Finding 1: a value token of ≥ ~1 040 characters smashed Teem's stack (fscanf "%s" into 1 025 bytes).
TEST_F(HostileInputTest, NrrdAsciiLongTokenIsRefusedBeforeTeem) {
    const auto e = expectInputError([] { readNrrdVolume(kRegress / "ascii-long-token.nrrd"); },
                                    kRegress / "ascii-long-token.nrrd", "data");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "at most 256 characters")) << e->what();
    const auto d = expectInputError([] { readNrrdVolume(kRegress / "text-long-token.nhdr"); },
                                    kRegress / "text-long-token.nhdr", "data");
    ASSERT_TRUE(d);
    EXPECT_TRUE(contains(d->what(), "text-long-token.ascii")) << "names the data file: " << d->what();
}

// Found by the fuzz suite (tests/fuzz, fuzz_nrrd): an unparsable header line of ~1 KB smashed the
// stack in Teem's biffAddf (it formats the line into a fixed buffer); an unknown magic leaked.
TEST_F(HostileInputTest, NrrdLongFieldLineAndBadMagicAreRefusedBeforeTeem) {
    const fs::path f = kRegress / "nrrd-long-field-line.nrrd";
    const auto e = expectInputError([&] { readNrrdVolume(f); }, f, "header");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "at most 512 characters")) << e->what();
    writeFile(path("m.nrrd"), "NRRD0999\ntype: float\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\n    ");
    expectInputError([&] { readNrrdVolume(path("m.nrrd")); }, path("m.nrrd"), "header");
    // Long key/value pairs (channel names) and comments are not header fields: still read.
    std::string names = "mvr_datasets:={\"mvr_datasets\": 1, \"channels\": [\"" + std::string(2000, 'a') + "\"]}";
    writeFile(path("k.nrrd"), "NRRD0004\n# " + std::string(2000, 'c') + "\ntype: float\ndimension: 3\nsizes: 1 1 1\n" + names +
                                  "\nencoding: ascii\n\n1.5\n");
    EXPECT_FLOAT_EQ(readNrrdVolume(path("k.nrrd")).values()[0], 1.5f);
    // Found by the CI fuzz run: a long field line that holds ":=" after its "type: " is a field line
    // to Teem (a key/value pair has its ":=" first) and crashed it the same way.
    const fs::path a = kRegress / "nrrd-long-field-with-assign.nrrd";
    const auto ea = expectInputError([&] { readNrrdVolume(a); }, a, "header");
    ASSERT_TRUE(ea);
    EXPECT_TRUE(contains(ea->what(), "at most 512 characters")) << ea->what();
}

// Found by the CI fuzz run (fuzz_nifti): a NIfTI-2 header whose dim[0] is out of [1, 7] in both
// byte orders sent nifticlib into endless recursion (a stack overflow); refused before nifticlib.
TEST_F(HostileInputTest, NiftiDim0OutOfRangeInBothOrdersIsRefusedBeforeNiftiLib) {
    const fs::path f = kRegress / "nifti2-dim0-both-orders.nii.gz";
    expectInputError([&] { readNiftiVolume(f); }, f, "dim[0]");
}

// Found by fuzz_nrrd under LeakSanitizer: a corrupt gzip-encoded NRRD leaked zlib's state in Teem
// (its decoder returns without closing the stream); the stream is checked before Teem reads it.
TEST_F(HostileInputTest, NrrdCorruptGzipIsAnInputErrorBeforeTeem) {
    const fs::path f = kRegress / "nrrd-gzip-corrupt.nrrd";
    const auto e = expectInputError([&] { readNrrdVolume(f); }, f, "data");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "corrupt gzip stream")) << e->what();
}

TEST_F(HostileInputTest, NrrdAsciiOrdinaryTokensStillRead) {
    const Volume v = readNrrdVolume(kRegress / "ascii-ok.nrrd");
    ASSERT_EQ(v.values().size(), 8u);
    EXPECT_FLOAT_EQ(v.values()[0], 1.f);
    EXPECT_FLOAT_EQ(v.values()[7], 8.f);
}

// Finding 3: a CRC / deflate error became resize(SIZE_MAX) ("vector::_M_default_append"), or
// (CRC, checked only at the trailer) was not noticed at all.
TEST_F(HostileInputTest, NiftiGzipCrcErrorIsAnInputError) {
    const auto e = expectInputError([] { readNiftiVolume(kRegress / "crc-error.nii.gz"); }, kRegress / "crc-error.nii.gz", "data");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "corrupt gzip stream")) << e->what();
}

TEST_F(HostileInputTest, NiftiGzipDeflateErrorIsAnInputError) {
    const auto e = expectInputError([] { readNiftiVolume(kRegress / "deflate-error.nii.gz"); },
                                    kRegress / "deflate-error.nii.gz", "data");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "corrupt gzip stream")) << e->what();
}

// Finding 2: a scene path that is a FIFO blocked loadScene for ever.
TEST_F(HostileInputTest, SceneFifoIsRefusedWithoutBlocking) {
    const fs::path fifo = path("scene.json");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    auto f = std::async(std::launch::async, [&] {
        try {
            loadScene(fifo, false);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    });
    if (f.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
        // Unblock the reader so the test can end, then fail.
        const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0) ::close(fd);
        FAIL() << "loadScene blocked on a FIFO";
    }
    const std::string what = f.get();
    EXPECT_TRUE(contains(what, "scene.json") && contains(what, "FIFO")) << what;
}

// Finding 4: a folder gave "basic_filebuf::underflow error reading the file: Is a directory" (no
// file); a symlink loop or an unreadable scene gave "expected a readable scene file" (no reason).
TEST_F(HostileInputTest, SceneFolderAndSymlinkLoopNameFileAndCause) {
    fs::create_directories(path("dir.json"));
    const auto d = expectInputError([&] { loadScene(path("dir.json"), false); }, path("dir.json"), "file");
    ASSERT_TRUE(d);
    EXPECT_TRUE(contains(d->what(), "a directory")) << d->what();
    fs::create_symlink("b.json", path("a.json"));
    fs::create_symlink("a.json", path("b.json"));
    const auto l = expectInputError([&] { loadScene(path("a.json"), false); }, path("a.json"), "file");
    ASSERT_TRUE(l);
    EXPECT_TRUE(contains(l->what(), "symbolic links")) << l->what();
}

// Runs f as an unprivileged user (root reads any file whatever its mode) in a child process and
// returns the message of what it threw ("" if nothing).
std::string messageAsUnprivileged(const std::function<void()>& f) {
    int fds[2];
    if (::pipe(fds) != 0) return "pipe failed";
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(fds[0]);
        if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(3);
        std::string msg;
        try {
            f();
        } catch (const std::exception& e) {
            msg = e.what();
        }
        if (::write(fds[1], msg.data(), msg.size()) < 0) ::_exit(4);
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string out;
    char buf[512];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, std::size_t(n));
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return out;
}

TEST_F(HostileInputTest, UnreadableFilesSayPermissionDenied) {
    // The test folder must be searchable by the unprivileged child.
    fs::permissions(dir_, fs::perms::all);
    writeVolume(sampleVolume({3, 3, 3}, 2), path("v.nii"));
    writeFile(path("s.json"), "{}");
    ::chmod(path("v.nii").c_str(), 0);
    ::chmod(path("s.json").c_str(), 0);
    const std::string nii = messageAsUnprivileged([&] { readNiftiVolume(path("v.nii")); });
    EXPECT_TRUE(contains(nii, "v.nii") && contains(nii, "Permission denied")) << nii;
    EXPECT_FALSE(contains(nii, "nifticlib")) << nii;
    const std::string scene = messageAsUnprivileged([&] { loadScene(path("s.json"), false); });
    EXPECT_TRUE(contains(scene, "s.json") && contains(scene, "Permission denied")) << scene;
}

nlohmann::json phantomSceneJson(const fs::path& dir) {
    PhantomParams p;
    p.size = 6;
    p.dims = 3;
    writePhantom(makePhantom(p), dir);
    std::ifstream in(dir / "scene.json");
    return nlohmann::json::parse(in);
}

void writeJson(const fs::path& p, const nlohmann::json& j) { writeFile(p, j.dump()); }

// Finding 4: mip_dimension ≥ D blamed the volume file; it is the scene's setting.
TEST_F(HostileInputTest, MipDimensionOutOfRangeBlamesTheScene) {
    nlohmann::json j = phantomSceneJson(dir_);
    j["settings"]["mip_dimension"] = 3;
    writeJson(path("mip.json"), j);
    const auto e = expectInputError([&] { loadScene(path("mip.json")); }, path("mip.json"), "settings.mip_dimension");
    ASSERT_TRUE(e);
    EXPECT_EQ(e->file(), path("mip.json").string());
    EXPECT_TRUE(contains(e->what(), "[0, 3)")) << e->what();
}

// Finding 4: a table without its regions blamed the transitions.
TEST_F(HostileInputTest, TransitionsWithoutRegionsBlameTheRegions) {
    nlohmann::json j = phantomSceneJson(dir_);
    j["transfer_function"].erase("regions");
    writeJson(path("t.json"), j);
    const auto e = expectInputError([&] { loadScene(path("t.json"), false); }, path("t.json"), "transfer_function.regions");
    ASSERT_TRUE(e);
    EXPECT_EQ(e->found(), "no regions");
}

// Finding 4: mvr_scene: -1 reported the range [0, 1048576] though only 1 is valid.
TEST_F(HostileInputTest, WrongSchemaVersionNamesTheOneVersion) {
    nlohmann::json j = phantomSceneJson(dir_);
    j["mvr_scene"] = -1;
    writeJson(path("v.json"), j);
    const auto e = expectInputError([&] { loadScene(path("v.json"), false); }, path("v.json"), "mvr_scene");
    ASSERT_TRUE(e);
    EXPECT_EQ(e->expected(), "schema version 1");
    EXPECT_EQ(e->found(), "-1");
}

// Finding 4: a mask with a bad extension listed the volume extensions but not .npy.
TEST_F(HostileInputTest, MaskExtensionErrorListsNpy) {
    writeFile(path("m.txt"), "x");
    const auto e = expectInputError([&] { readMask(path("m.txt"), {2, 2, 2}); }, path("m.txt"), "extension");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->expected(), ".npy")) << e->what();
}

// Finding 4: `--out ""` and `--out <folder>` failed only at the rename, after the whole frame.
TEST_F(HostileInputTest, WritableTargetIsCheckedUpFront) {
    auto message = [](const fs::path& p) {
        try {
            checkWritableTarget(p);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_TRUE(contains(message(""), "empty path"));
    EXPECT_TRUE(contains(message(dir_), "is a directory"));
    EXPECT_TRUE(contains(message(path("no/such/a.png")), "does not exist"));
    EXPECT_TRUE(contains(message("/dev/null"), "not a regular file"));
    EXPECT_EQ(message(path("ok.png")), "");
    EXPECT_THROW(AtomicFile(""), std::runtime_error);
    EXPECT_TRUE(entries().empty());
}

} // namespace
} // namespace mvr::io::test
