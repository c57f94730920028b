// gzip / bzip2 NRRD data (core/io/NrrdFormat.cpp): decoded once by zlib / libbz2 straight into the
// Volume (io/StreamedVolume.h), with the messages of the stream checks that ran before Teem;
// the cases still read by Teem (several data files, a byte skip) give the same values.
#include "GzipBytes.h"
#include "IoTestUtil.h"

#include "core/io/NrrdFormat.h"
#include "core/io/VolumeIO.h"

#include <cstdlib>
#include <fstream>
#include <new>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace mvr::io::test {
namespace {

class NrrdCompressedIo : public IoTest {};

const std::string kHead = "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nendian: little\n";

std::vector<float> ramp(std::size_t n, float base = 0.f) {
    std::vector<float> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = base + 0.5f * float(i);
    return v;
}

TEST_F(NrrdCompressedIo, AttachedGzipDataIsReadAndTrailingDataIgnored) {
    const std::vector<float> want = ramp(24);
    const fs::path p = path("g.nrrd");
    writeFile(p, kHead + "encoding: gzip\n\n" + gzipBytes(bytesOf(want)));
    EXPECT_EQ(readVolume(p).values(), want);
    // More data than the header needs (in the stream, and bytes after it): the first 24 values.
    const fs::path more = path("more.nrrd");
    writeFile(more, kHead + "encoding: gzip\n\n" + gzipBytes(bytesOf(ramp(40))) + "trailing junk");
    EXPECT_EQ(readVolume(more).values(), want);
}

TEST_F(NrrdCompressedIo, AShortGzipStreamIsAFileLengthError) {
    const fs::path p = path("short.nrrd");
    writeFile(p, kHead + "encoding: gzip\n\n" + gzipBytes(bytesOf(ramp(20))));
    const auto e = expectInputError([&] { (void)readVolume(p); }, p, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "96 bytes of data once decompressed")) << e->what();
    EXPECT_TRUE(contains(e->what(), "80 bytes in the gzip data")) << e->what();
}

TEST_F(NrrdCompressedIo, ACorruptGzipStreamIsADataError) {
    std::string gz = gzipBytes(bytesOf(ramp(24)));
    gz[gz.size() - 6] = char(gz[gz.size() - 6] ^ 0x5a); // the CRC: only the trailer tells
    const fs::path crc = path("crc.nrrd");
    writeFile(crc, kHead + "encoding: gzip\n\n" + gz);
    auto e = expectInputError([&] { (void)readVolume(crc); }, crc, "data");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "corrupt gzip stream")) << e->what();
    std::string bad = gzipBytes(bytesOf(ramp(24)));
    for (std::size_t i = 12; i < bad.size() - 8; ++i) bad[i] = char(0xff); // the deflate blocks
    const fs::path deflate = path("deflate.nrrd");
    writeFile(deflate, kHead + "encoding: gzip\n\n" + bad);
    e = expectInputError([&] { (void)readVolume(deflate); }, deflate, "data");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "corrupt gzip stream")) << e->what();
}

TEST_F(NrrdCompressedIo, Bzip2ShortAndCorruptStreamsAreErrors) {
    const Volume v(VolumeSize{4, 3, 2}, 1, ramp(24), "ramp");
    const fs::path ok = path("ok.nrrd");
    writeNrrdVolume(v, ok, NrrdDataEncoding::Bzip2);
    EXPECT_EQ(readVolume(ok).values(), ramp(24));
    // The same stream under a header claiming more values: short.
    std::string text = readFile(ok);
    const std::size_t sizes = text.find("sizes: 4 3 2");
    ASSERT_NE(sizes, std::string::npos);
    std::string longer = text;
    longer.replace(sizes, 12, "sizes: 4 3 3");
    const fs::path shortFile = path("short.nrrd");
    writeFile(shortFile, longer);
    auto e = expectInputError([&] { (void)readVolume(shortFile); }, shortFile, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "bytes in the bzip2 data")) << e->what();
    // Bytes of the compressed blocks overwritten: libbz2 reports the block CRC or the data.
    std::string corrupt = text;
    const std::size_t data = corrupt.find("\n\nBZh");
    ASSERT_NE(data, std::string::npos);
    for (std::size_t i = data + 2 + 10; i < data + 2 + 30 && i < corrupt.size(); ++i) corrupt[i] = char(corrupt[i] ^ 0x33);
    const fs::path bad = path("bad.nrrd");
    writeFile(bad, corrupt);
    e = expectInputError([&] { (void)readVolume(bad); }, bad, "data");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), "corrupt bzip2 stream")) << e->what();
}

// Read by the stream check, then Teem (not streamed): several data files, a byte skip.
TEST_F(NrrdCompressedIo, ListedGzipFilesAndAByteSkipStillReadTheirValues) {
    const std::vector<float> want = ramp(24, 1.f);
    const std::vector<float> a(want.begin(), want.begin() + 12), b(want.begin() + 12, want.end());
    writeFile(path("a.gz"), gzipBytes(bytesOf(a)));
    writeFile(path("b.gz"), gzipBytes(bytesOf(b)));
    const fs::path list = path("list.nhdr");
    writeFile(list, kHead + "encoding: gzip\ndata file: LIST 2\na.gz\nb.gz\n");
    EXPECT_EQ(readVolume(list).values(), want);
    // "byte skip" of gzip data skips decompressed bytes (Teem's convention).
    const fs::path skip = path("skip.nhdr");
    writeFile(path("skip.gz"), gzipBytes(std::string(8, 'x') + bytesOf(want)));
    writeFile(skip, kHead + "encoding: gzip\nbyte skip: 8\ndata file: skip.gz\n");
    EXPECT_EQ(readVolume(skip).values(), want);
}

TEST_F(NrrdCompressedIo, ASmallFileClaimingGigabytesIsCheckedBeforeTheValuesAreAllocated) {
    // 1 GiB of floats claimed by 4 MiB of bzip2 (no ratio bound applies to bzip2): the stream is
    // read through first and found short, before a 1 GiB buffer exists.
    const std::string head = "NRRD0004\ntype: float\ndimension: 3\nsizes: 1024 1024 256\nendian: little\n";
    const Volume v(VolumeSize{1024, 1024, 1}, 1, std::vector<float>(1024 * 1024, 0.f), "zeros");
    const fs::path small = path("zeros.nrrd");
    writeNrrdVolume(v, small, NrrdDataEncoding::Bzip2);
    std::string text = readFile(small);
    const std::size_t data = text.find("\n\nBZh");
    ASSERT_NE(data, std::string::npos);
    const fs::path p = path("claim.nrrd");
    writeFile(p, head + "encoding: bzip2\n\n" + text.substr(data + 2));
    const auto e = expectInputError([&] { (void)readVolume(p); }, p, "file length");
    ASSERT_TRUE(e);
    EXPECT_TRUE(contains(e->what(), std::to_string(1024ull * 1024 * 256 * 4) + " bytes of data once decompressed")) << e->what();
    // The same in a child whose address space may grow by 256 MiB only: allocating the 1 GiB of
    // values first would fail there (bad_alloc, exit 2) instead of giving the length error (exit 0).
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        long pages = 0;
        std::ifstream("/proc/self/statm") >> pages;
        const rlim_t limit = rlim_t(pages) * rlim_t(::sysconf(_SC_PAGESIZE)) + (rlim_t(256) << 20);
        const rlimit r{limit, limit};
        if (::setrlimit(RLIMIT_AS, &r) != 0) ::_exit(6);
        try {
            (void)readVolume(p);
            ::_exit(3);
        } catch (const InputError& err) {
            ::_exit(contains(err.what(), "file length") ? 0 : 4);
        } catch (const std::bad_alloc&) {
            ::_exit(2);
        } catch (...) {
            ::_exit(5);
        }
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "2: the values were allocated before the stream was found short";
}

} // namespace
} // namespace mvr::io::test
