#include "core/io/NrrdFormat.h"

#include "core/Error.h"
#include "core/io/AtomicFile.h"
#include "core/io/BinaryFile.h"
#include "core/io/ByteOrder.h"
#include "core/io/ChannelNames.h"
#include "core/io/Extent.h"
#include "core/io/MappedVolume.h"
#include "core/io/ScalarDecode.h"
#include "core/io/StreamedVolume.h"

#include <teem/nrrd.h>
#include <zlib.h>
#include <bzlib.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mvr::io {

namespace {

// Teem reports through biff, a global message queue; take and clear it.
std::string biffMessage() {
    char* err = biffGetDone(NRRD);
    std::string s = err ? err : "";
    std::free(err);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    for (char& c : s)
        if (c == '\n') c = ' ';
    return s.empty() ? "an error Teem did not describe" : s;
}

struct NrrdHandle {
    Nrrd* n = nrrdNew();
    bool ownsData = true;
    ~NrrdHandle() {
        if (ownsData) nrrdNuke(n);
        else nrrdNix(n);
    }
    NrrdHandle() = default;
    NrrdHandle(const NrrdHandle&) = delete;
    NrrdHandle& operator=(const NrrdHandle&) = delete;
};

struct IoHandle {
    NrrdIoState* nio = nrrdIoStateNew();
    ~IoHandle() { nrrdIoStateNix(nio); }
    IoHandle() = default;
    IoHandle(const IoHandle&) = delete;
    IoHandle& operator=(const IoHandle&) = delete;
};

std::optional<ScalarType> scalarTypeOf(int type) {
    switch (type) {
    case nrrdTypeChar: return ScalarType{'i', 1};
    case nrrdTypeUChar: return ScalarType{'u', 1};
    case nrrdTypeShort: return ScalarType{'i', 2};
    case nrrdTypeUShort: return ScalarType{'u', 2};
    case nrrdTypeInt: return ScalarType{'i', 4};
    case nrrdTypeUInt: return ScalarType{'u', 4};
    case nrrdTypeLLong: return ScalarType{'i', 8};
    case nrrdTypeULLong: return ScalarType{'u', 8};
    case nrrdTypeFloat: return ScalarType{'f', 4};
    case nrrdTypeDouble: return ScalarType{'f', 8};
    default: return std::nullopt;
    }
}

struct Layout {
    VolumeSize size;
    std::int64_t dims = 1;
    int type = nrrdTypeUnknown;
    unsigned spatial[3] = {0, 1, 2}; // axis indices of x, y, z
    bool componentsLast = false;
    bool operator==(const Layout& o) const {
        return size == o.size && dims == o.dims && type == o.type && componentsLast == o.componentsLast;
    }
};

std::int64_t axisSize(const Nrrd* n, unsigned ax) {
    const std::size_t s = n->axis[ax].size;
    return s > std::size_t(INT64_MAX) ? INT64_MAX : std::int64_t(s);
}

bool isSpatialKind(int kind) { return kind == nrrdKindDomain || kind == nrrdKindSpace || kind == nrrdKindTime; }

Layout layoutOf(const Nrrd* n, const std::string& file) {
    Layout l;
    l.type = n->type;
    if (!scalarTypeOf(n->type))
        throw InputError(file, "type", "a scalar type (int8 … uint64, float, double)",
                         n->type == nrrdTypeBlock ? "block" : std::to_string(n->type));
    if (n->dim != 3 && n->dim != 4)
        throw InputError(file, "dimension", "3 (scalar X,Y,Z) or 4 (components plus X,Y,Z)", std::to_string(n->dim));
    if (n->dim == 4) {
        // NRRD puts the fastest axis first, so components first is the norm; accept them last
        // only when the header says unmistakably that axes 0..2 are space and axis 3 is not.
        const int k3 = n->axis[3].kind;
        l.componentsLast = isSpatialKind(n->axis[0].kind) && isSpatialKind(n->axis[1].kind) &&
                           isSpatialKind(n->axis[2].kind) && k3 != nrrdKindUnknown && !isSpatialKind(k3);
        if (l.componentsLast) {
            l.dims = axisSize(n, 3);
        } else {
            l.dims = axisSize(n, 0);
            l.spatial[0] = 1, l.spatial[1] = 2, l.spatial[2] = 3;
        }
    }
    l.size.x = checkedExtent(axisSize(n, l.spatial[0]), file, "size.x");
    l.size.y = checkedExtent(axisSize(n, l.spatial[1]), file, "size.y");
    l.size.z = checkedExtent(axisSize(n, l.spatial[2]), file, "size.z");
    Volume::checkedValueCount(l.size, l.dims, file);
    return l;
}

// A "data file:" format is the file's text: only one integer conversion (%d, %03d, …) may reach
// sprintf — Teem's and ours.
void checkNumberFormat(const std::string& format, const std::filesystem::path& header) {
    int conversions = 0;
    for (std::size_t i = 0; i < format.size(); ++i) {
        if (format[i] != '%') continue;
        if (i + 1 < format.size() && format[i + 1] == '%') {
            ++i;
            continue;
        }
        std::size_t q = i + 1;
        while (q < format.size() && (format[q] == '0' || format[q] == '-' || format[q] == '+' || format[q] == ' ')) ++q;
        while (q < format.size() && format[q] >= '0' && format[q] <= '9') ++q;
        if (q >= format.size() || (format[q] != 'd' && format[q] != 'i' && format[q] != 'u')) conversions = 99;
        ++conversions;
        i = q;
    }
    if (conversions != 1)
        throw InputError(header.string(), "data file", "a file name format with one integer conversion (%d)", format);
}

// The names of a numbered "data file: <format> <min> <max> <step>" (the format checked first).
std::vector<std::string> numberedNames(const std::string& format, long long lo, long long hi, long long step,
                                       const std::filesystem::path& header) {
    checkNumberFormat(format, header);
    if (step == 0 || (step > 0) != (hi >= lo))
        throw InputError(header.string(), "data file", "a min max step range that ends",
                         std::to_string(lo) + " " + std::to_string(hi) + " " + std::to_string(step));
    const long long count = (hi - lo) / step + 1;
    if (count > (1 << 20)) throw InputError(header.string(), "data file", "at most 2^20 data files", std::to_string(count));
    std::vector<std::string> out;
    std::vector<char> buf(format.size() + 32);
    for (long long i = 0; i < count; ++i) {
        std::snprintf(buf.data(), buf.size(), format.c_str(), int(lo + i * step));
        out.emplace_back(buf.data());
    }
    return out;
}

constexpr std::size_t kMaxHeaderLine = 512;

// Control bytes shown as '?' (for messages that quote the file).
std::string printable(std::string s) {
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return s;
}

// Before Teem reads the header: it sprintf's a "data file:" format from the file and opens the
// data files even when told to skip the data (a FIFO blocks it for good). So the field is looked
// at here first: a format must be safe, and a named data file that exists must be a regular file.
void precheckDataFileField(const std::filesystem::path& header) {
    std::ifstream in(header, std::ios::binary);
    if (!in) return; // Teem reports it
    std::string line;
    std::size_t read = 0;
    bool first = true, list = false;
    std::vector<std::string> names;
    while (std::getline(in, line) && read < (std::size_t(1) << 20)) {
        read += line.size() + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (first) { // the magic "NRRD000x"; Teem leaks its line buffers on an unknown one
            first = false;
            if (line.size() != 8 || line.compare(0, 7, "NRRD000") != 0 || line[7] < '1' || line[7] > '5')
                throw InputError(header.string(), "header", "the magic NRRD0001 … NRRD0005 on the first line",
                                 "'" + printable(line.substr(0, 40)) + "'");
            continue;
        }
        // Teem formats a line it cannot parse into a fixed 1 025-byte message buffer (biffAddf):
        // a longer field line smashes its stack. No field of a 3-D/4-D header needs that much;
        // comments and key/value pairs (e.g. the channel names) are not limited. A key/value
        // pair is a line whose ":=" comes before any ": " — "type: …:=…" is a (bad) field line,
        // and a long one crashed Teem the same way (found by the fuzz run).
        const std::size_t assign = line.find(":="), fieldSep = line.find(": ");
        const bool keyValue = assign != std::string::npos && (fieldSep == std::string::npos || assign < fieldSep);
        if (line.size() > kMaxHeaderLine && line[0] != '#' && !keyValue)
            throw InputError(header.string(), "header",
                             "header lines of at most " + std::to_string(kMaxHeaderLine) + " characters",
                             "a line of " + std::to_string(line.size()) + " characters: '" +
                                 printable(line.substr(0, 40)) + "…'");
        if (list) {
            if (line.empty()) break;
            if (line.size() > kMaxHeaderLine)
                throw InputError(header.string(), "data file",
                                 "data file names of at most " + std::to_string(kMaxHeaderLine) + " characters",
                                 std::to_string(line.size()) + " characters");
            names.push_back(line);
            continue;
        }
        if (line.empty()) break; // end of the header: attached data follows
        if (line[0] == '#') continue;
        const std::size_t colon = line.find(':');
        if (colon == std::string::npos) continue;
        std::string key = line.substr(0, colon);
        key.erase(std::remove(key.begin(), key.end(), ' '), key.end());
        if (key != "datafile") continue;
        std::string value = line.substr(colon + 1);
        const std::size_t b = value.find_first_not_of(" \t");
        value = b == std::string::npos ? std::string() : value.substr(b);
        std::istringstream tokens(value);
        std::string first_;
        tokens >> first_;
        if (first_ == "LIST") {
            list = true;
        } else if (value.find('%') != std::string::npos) {
            long long lo = 0, hi = 0, step = 0;
            if (tokens >> lo >> hi >> step) {
                const std::vector<std::string> numbered = numberedNames(first_, lo, hi, step, header);
                names.insert(names.end(), numbered.begin(), numbered.end());
            } else {
                checkNumberFormat(first_, header); // Teem refuses the line, but it formats first
            }
        } else {
            names.push_back(value);
        }
    }
    const std::filesystem::path dir = header.parent_path();
    for (const std::string& name : names) {
        if (name == "-") throw InputError(header.string(), "data file", "a file (not standard input, '-')", "-");
        const std::filesystem::path f = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : dir / name;
        std::error_code ec;
        if (std::filesystem::exists(f, ec) && !std::filesystem::is_regular_file(f, ec))
            throw InputError(header.string(), "data file", "a regular file", f.string() + " (not a regular file)");
    }
}

// Teem's ASCII decoder reads each value with fscanf("%s") into a fixed 1 025-byte buffer
// (AIR_STRLEN_HUGE): a longer token overruns its stack. No number needs more than a few dozen
// characters, so the text is scanned first and a long token is refused here.
constexpr std::size_t kMaxAsciiToken = 256;

// Scans `f` from `offset` for a whitespace-separated token longer than kMaxAsciiToken.
void checkAsciiTokens(const std::filesystem::path& f, std::uint64_t offset, const std::filesystem::path& header) {
    std::ifstream in(f, std::ios::binary);
    if (!in) return; // Teem reports it
    in.seekg(std::streamoff(offset));
    std::vector<char> buf(std::size_t(1) << 16);
    std::size_t run = 0;
    std::uint64_t at = offset;
    while (in) {
        in.read(buf.data(), std::streamsize(buf.size()));
        const std::size_t got = std::size_t(in.gcount());
        for (std::size_t i = 0; i < got; ++i, ++at) {
            const unsigned char c = static_cast<unsigned char>(buf[i]);
            if (c == ' ' || (c >= '\t' && c <= '\r')) {
                run = 0;
            } else if (++run > kMaxAsciiToken) {
                throw InputError(header.string(), "data",
                                 "ASCII values of at most " + std::to_string(kMaxAsciiToken) + " characters each",
                                 "a value longer than that at byte " + std::to_string(at - kMaxAsciiToken) + " of " +
                                     f.string());
            }
        }
        if (got == 0) break;
    }
}

// Where attached data starts: after the blank line that ends the header.
std::uint64_t attachedDataOffset(const std::filesystem::path& header) {
    std::ifstream in(header, std::ios::binary);
    std::string line;
    std::uint64_t at = 0;
    while (std::getline(in, line)) {
        at += line.size() + 1;
        if (line.empty() || line == "\r") return at;
    }
    return at;
}

// The offset in a detached data file after its "line skip" lines (Teem skips them first).
std::uint64_t lineSkipOffset(const std::filesystem::path& f, unsigned lines) {
    std::ifstream in(f, std::ios::binary);
    std::uint64_t at = 0;
    for (unsigned i = 0; i < lines && in; ++i) {
        in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        at = in ? std::uint64_t(in.tellg()) : at;
    }
    return at;
}

// Teem's gzip decoder returns on a corrupt or short stream without closing it (zlib's inflate
// state, ~56 KB, leaks per failure) and says only "error reading": the streams are inflated here
// first, each data file from `offset`, so that Teem only ever reads intact data of the right length.
void checkGzipData(const std::vector<std::filesystem::path>& files, const std::vector<std::uint64_t>& offsets,
                   std::uint64_t bytes, const std::filesystem::path& header) {
    std::uint64_t total = 0;
    std::vector<unsigned char> buf(std::size_t(1) << 16);
    for (std::size_t i = 0; i < files.size(); ++i) {
        const int fd = ::open(files[i].c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) return; // Teem reports it
        if (::lseek(fd, off_t(offsets[i]), SEEK_SET) != off_t(offsets[i])) {
            ::close(fd);
            return;
        }
        gzFile g = gzdopen(fd, "rb"); // owns fd
        if (!g) {
            ::close(fd);
            return;
        }
        for (;;) {
            const int got = gzread(g, buf.data(), unsigned(buf.size()));
            if (got < 0) {
                int err = 0;
                const std::string why = gzerror(g, &err);
                gzclose(g);
                throw InputError(header.string(), "data", "an intact gzip stream",
                                 "a corrupt gzip stream in " + files[i].string() + " (" + why + ") after " +
                                     std::to_string(total) + " bytes");
            }
            if (got == 0) break;
            total += std::uint64_t(got);
            if (total > bytes + (std::uint64_t(1) << 20)) break; // enough: the rest is Teem's (trailing data)
        }
        gzclose(g);
    }
    if (total < bytes)
        throw InputError(header.string(), "file length", std::to_string(bytes) + " bytes of data once decompressed",
                         std::to_string(total) + " bytes in the gzip data");
}

// The same for bzip2: Teem's decoder leaks libbz2's state (~3.7 MB) on a corrupt stream.
void checkBzip2Data(const std::vector<std::filesystem::path>& files, const std::vector<std::uint64_t>& offsets,
                    std::uint64_t bytes, const std::filesystem::path& header) {
    std::uint64_t total = 0;
    std::vector<char> buf(std::size_t(1) << 16);
    for (std::size_t i = 0; i < files.size(); ++i) {
        std::FILE* f = std::fopen(files[i].c_str(), "rb");
        if (!f) return; // Teem reports it
        if (std::fseek(f, long(offsets[i]), SEEK_SET) != 0) {
            std::fclose(f);
            return;
        }
        int err = BZ_OK;
        BZFILE* b = BZ2_bzReadOpen(&err, f, 0, 0, nullptr, 0);
        std::string bad;
        while (err == BZ_OK) {
            const int got = BZ2_bzRead(&err, b, buf.data(), int(buf.size()));
            if (err == BZ_OK || err == BZ_STREAM_END) total += std::uint64_t(std::max(got, 0));
            if (total > bytes + (std::uint64_t(1) << 20)) break;
        }
        if (err != BZ_OK && err != BZ_STREAM_END) bad = "libbz2 error " + std::to_string(err);
        int closeErr = BZ_OK;
        BZ2_bzReadClose(&closeErr, b);
        std::fclose(f);
        if (!bad.empty())
            throw InputError(header.string(), "data", "an intact bzip2 stream",
                             "a corrupt bzip2 stream in " + files[i].string() + " (" + bad + ") after " +
                                 std::to_string(total) + " bytes");
    }
    if (total < bytes)
        throw InputError(header.string(), "file length", std::to_string(bytes) + " bytes of data once decompressed",
                         std::to_string(total) + " bytes in the bzip2 data");
}

// How far past the data a stream is read to reach its end (and a gzip trailer's CRC check), as
// the checks above do; what lies further is trailing data, ignored as Teem ignores it.
constexpr std::uint64_t kTrailingReadBytes = std::uint64_t(1) << 20;

// gzip data decoded by zlib (as checkGzipData reads it, corrupt and short streams reported with the
// same messages) for loadStreamed: the data is decompressed once, straight into the Volume.
class GzipDataStream final : public ByteStream {
public:
    GzipDataStream(const std::filesystem::path& f, std::uint64_t offset, const std::filesystem::path& header)
        : file_(f), header_(header) {
        const int fd = ::open(f.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw InputError(f.string(), "file", "a readable file", "cannot open: " + errnoText());
        if (::lseek(fd, off_t(offset), SEEK_SET) != off_t(offset)) {
            ::close(fd);
            throw InputError(f.string(), "file", "a seekable file", "cannot seek to byte " + std::to_string(offset));
        }
        g_ = gzdopen(fd, "rb"); // owns fd
        if (!g_) {
            ::close(fd);
            throw InputError(f.string(), "file", "a readable gzip stream", "zlib cannot open it");
        }
        gzbuffer(g_, 1u << 16);
    }
    ~GzipDataStream() override { gzclose(g_); }
    GzipDataStream(const GzipDataStream&) = delete;
    GzipDataStream& operator=(const GzipDataStream&) = delete;

    std::size_t read(unsigned char* dst, std::size_t n) override {
        const int got = gzread(g_, dst, unsigned(std::min<std::size_t>(n, 1u << 30)));
        if (got < 0) {
            int err = 0;
            const std::string why = gzerror(g_, &err);
            throw InputError(header_.string(), "data", "an intact gzip stream",
                             "a corrupt gzip stream in " + file_.string() + " (" + why + ") after " + std::to_string(total_) +
                                 " bytes");
        }
        total_ += std::uint64_t(got);
        return std::size_t(got);
    }
    [[noreturn]] void shortData(std::uint64_t got, std::uint64_t need) override {
        throw InputError(header_.string(), "file length", std::to_string(need) + " bytes of data once decompressed",
                         std::to_string(got) + " bytes in the gzip data");
    }
    void finish() override { readPast(kTrailingReadBytes); }

private:
    std::filesystem::path file_, header_;
    gzFile g_ = nullptr;
    std::uint64_t total_ = 0;
};

// The same for bzip2 (libbz2, as checkBzip2Data reads it).
class Bzip2DataStream final : public ByteStream {
public:
    Bzip2DataStream(const std::filesystem::path& f, std::uint64_t offset, const std::filesystem::path& header)
        : file_(f), header_(header) {
        f_ = std::fopen(f.c_str(), "rb");
        if (!f_) throw InputError(f.string(), "file", "a readable file", "cannot open: " + errnoText());
        if (std::fseek(f_, long(offset), SEEK_SET) != 0) {
            std::fclose(f_);
            throw InputError(f.string(), "file", "a seekable file", "cannot seek to byte " + std::to_string(offset));
        }
        int err = BZ_OK;
        b_ = BZ2_bzReadOpen(&err, f_, 0, 0, nullptr, 0);
        if (err != BZ_OK) {
            if (b_) BZ2_bzReadClose(&err, b_);
            std::fclose(f_);
            throw InputError(header.string(), "data", "an intact bzip2 stream",
                             "a bzip2 stream libbz2 cannot open in " + f.string() + " (libbz2 error " + std::to_string(err) + ")");
        }
    }
    ~Bzip2DataStream() override {
        int err = BZ_OK;
        BZ2_bzReadClose(&err, b_);
        std::fclose(f_);
    }
    Bzip2DataStream(const Bzip2DataStream&) = delete;
    Bzip2DataStream& operator=(const Bzip2DataStream&) = delete;

    std::size_t read(unsigned char* dst, std::size_t n) override {
        std::size_t done = 0;
        while (done < n && !ended_) { // libbz2 may return less than asked before the end
            int err = BZ_OK;
            const int got = BZ2_bzRead(&err, b_, dst + done, int(std::min<std::size_t>(n - done, 1u << 30)));
            if (err != BZ_OK && err != BZ_STREAM_END)
                throw InputError(header_.string(), "data", "an intact bzip2 stream",
                                 "a corrupt bzip2 stream in " + file_.string() + " (libbz2 error " + std::to_string(err) +
                                     ") after " + std::to_string(total_) + " bytes");
            ended_ = err == BZ_STREAM_END;
            done += std::size_t(std::max(got, 0));
            total_ += std::uint64_t(std::max(got, 0));
            if (got <= 0 && !ended_) break;
        }
        return done;
    }
    [[noreturn]] void shortData(std::uint64_t got, std::uint64_t need) override {
        throw InputError(header_.string(), "file length", std::to_string(need) + " bytes of data once decompressed",
                         std::to_string(got) + " bytes in the bzip2 data");
    }
    void finish() override { readPast(kTrailingReadBytes); } // read() gives 0 once ended_

private:
    std::filesystem::path file_, header_;
    std::FILE* f_ = nullptr;
    BZFILE* b_ = nullptr;
    bool ended_ = false;
    std::uint64_t total_ = 0;
};

// A stream is checked whole before its region's values are allocated when those would exceed
// kStreamPrecheckBytes and the data is more than kStreamPrecheckRatio times the file.
constexpr std::uint64_t kStreamPrecheckBytes = std::uint64_t(64) << 20;
constexpr std::uint64_t kStreamPrecheckRatio = 32;

// Deflate's output is at least 1/1032 of its input (RFC 1951: a 258-byte match in 2 bits, ≈ 1032:1).
constexpr std::uint64_t kMaxDeflateRatio = 1032;

// The files the data is read from, resolved like Teem does (header-relative unless absolute): the
// header's own file for attached data; the "data file:" single name, LIST or "%d" format range.
std::vector<std::filesystem::path> dataFiles(const NrrdIoState* nio, const std::filesystem::path& header) {
    const std::filesystem::path dir = nio->path && *nio->path ? std::filesystem::path(nio->path) : header.parent_path();
    auto resolved = [&](const std::string& name) {
        const std::filesystem::path f(name);
        return name == "-" || f.is_absolute() ? f : dir / f;
    };
    std::vector<std::filesystem::path> out;
    if (nio->dataFNFormat) {
        for (const std::string& name :
             numberedNames(nio->dataFNFormat, nio->dataFNMin, nio->dataFNMax, nio->dataFNStep, header))
            out.push_back(resolved(name));
    } else if (nio->dataFNArr && nio->dataFNArr->len > 0) {
        for (unsigned i = 0; i < nio->dataFNArr->len; ++i) out.push_back(resolved(nio->dataFN[i]));
    } else {
        out.push_back(header); // attached
    }
    return out;
}

double usableSpacing(double s) {
    s = std::fabs(s);
    return std::isfinite(s) && s > 0.0 ? s : 1.0;
}

// Spacing, origin and dimension names from the header (loaded with or without the data).
void metadataOf(Nrrd* n, const Layout& layout, glm::dvec3& spacing, glm::dvec3& origin, std::vector<std::string>& names) {
    for (int i = 0; i < 3; ++i) {
        double s = AIR_NAN, dir[NRRD_SPACE_DIM_MAX];
        const int status = nrrdSpacingCalculate(n, layout.spatial[i], &s, dir);
        if (status == nrrdSpacingStatusScalarNoSpace || status == nrrdSpacingStatusScalarWithSpace ||
            status == nrrdSpacingStatusDirection)
            spacing[i] = usableSpacing(s);
    }
    double o[NRRD_SPACE_DIM_MAX];
    const unsigned sdim = nrrdSpaceOriginGet(n, o);
    if (sdim >= 3 && std::isfinite(o[0]) && std::isfinite(o[1]) && std::isfinite(o[2])) origin = {o[0], o[1], o[2]};
    if (char* kv = nrrdKeyValueGet(n, kChannelNamesKey)) { // a copy (Teem's default)
        names = parseChannelNames(kv, layout.dims);
        std::free(kv);
    }
}

// The data as one gzip member (zlib) or one bzip2 stream (libbz2), in pieces into `f`.
void writeGzip(AtomicFile& f, const unsigned char* data, std::size_t n, const std::filesystem::path& p) {
    z_stream z{};
    if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        throw std::runtime_error(p.string() + ": cannot initialise gzip compression");
    std::unique_ptr<z_stream, int (*)(z_stream*)> end(&z, deflateEnd);
    std::vector<unsigned char> out(std::size_t(1) << 16);
    int rc = Z_OK;
    do {
        const std::size_t piece = std::min<std::size_t>(n, 1u << 30);
        z.next_in = const_cast<unsigned char*>(data);
        z.avail_in = uInt(piece);
        data += piece;
        n -= piece;
        const int mode = n == 0 ? Z_FINISH : Z_NO_FLUSH;
        do {
            z.next_out = out.data();
            z.avail_out = uInt(out.size());
            rc = deflate(&z, mode);
            if (rc == Z_STREAM_ERROR) throw std::runtime_error(p.string() + ": gzip compression failed");
            writeBytes(f, out.data(), out.size() - z.avail_out, p);
        } while (z.avail_out == 0 || (mode == Z_FINISH && rc != Z_STREAM_END));
    } while (n > 0);
}

void writeBzip2(AtomicFile& f, const unsigned char* data, std::size_t n, const std::filesystem::path& p) {
    bz_stream b{};
    if (BZ2_bzCompressInit(&b, 9, 0, 0) != BZ_OK) throw std::runtime_error(p.string() + ": cannot initialise bzip2 compression");
    std::unique_ptr<bz_stream, int (*)(bz_stream*)> end(&b, BZ2_bzCompressEnd);
    std::vector<char> out(std::size_t(1) << 16);
    int rc = BZ_RUN_OK;
    do {
        const std::size_t piece = std::min<std::size_t>(n, 1u << 30);
        b.next_in = reinterpret_cast<char*>(const_cast<unsigned char*>(data));
        b.avail_in = unsigned(piece);
        data += piece;
        n -= piece;
        const int mode = n == 0 ? BZ_FINISH : BZ_RUN;
        do {
            b.next_out = out.data();
            b.avail_out = unsigned(out.size());
            rc = BZ2_bzCompress(&b, mode);
            if (rc < 0) throw std::runtime_error(p.string() + ": bzip2 compression failed (libbz2 error " + std::to_string(rc) + ")");
            writeBytes(f, out.data(), out.size() - b.avail_out, p);
        } while (mode == BZ_FINISH ? rc != BZ_STREAM_END : b.avail_in > 0);
    } while (n > 0);
}

} // namespace

Volume readNrrdVolume(const std::filesystem::path& p, const VolumeRegion& region, VolumeSize* fullSize) {
    const std::string file = p.string();
    regularFileSize(p);
    precheckDataFileField(p);

    // Pass 1: header only, so absurd sizes are rejected before Teem allocates the data.
    Layout layout;
    {
        NrrdHandle h;
        IoHandle io;
        io.nio->skipData = AIR_TRUE;
        if (nrrdLoad(h.n, file.c_str(), io.nio)) throw InputError(file, "header", "a valid NRRD header", biffMessage());
        layout = layoutOf(h.n, file);
        // Teem allocates the whole data before it reads, so a tiny file claiming gigabytes must
        // fail here: the data files (the header's own, or the detached ones it names) must be
        // regular files that can hold the data in this encoding.
        const std::uint64_t values = std::uint64_t(layout.size.voxels() * layout.dims);
        const std::uint64_t bytes = values * std::uint64_t(scalarTypeOf(layout.type)->size);
        // The data files, resolved once for every check and path below.
        const std::vector<std::filesystem::path> files = dataFiles(io.nio, p);
        const bool attached = files.size() == 1 && files[0] == p;
        std::uint64_t have = 0;
        // ('-' and non-regular files were refused before Teem; a missing one is named here.)
        for (const std::filesystem::path& f : files) have += regularFileSize(f);
        const NrrdEncoding* enc = io.nio->encoding;
        std::string need; // what the data needs at the least, in this encoding
        if (enc == nrrdEncodingRaw && have < bytes)
            need = std::to_string(bytes) + " bytes of raw data (W·H·Z·D·" + std::to_string(scalarTypeOf(layout.type)->size) + ")";
        else if (enc == nrrdEncodingGzip && have < bytes / kMaxDeflateRatio)
            need = std::to_string(bytes / kMaxDeflateRatio) + " bytes of gzip data (deflate compresses at most " +
                   std::to_string(kMaxDeflateRatio) + ":1; the data is " + std::to_string(bytes) + " bytes)";
        else if (enc == nrrdEncodingAscii && have < values)
            need = std::to_string(values) + " bytes of text (one value per voxel and dimension at the least)";
        else if (enc == nrrdEncodingHex && have < 2 * bytes)
            need = std::to_string(2 * bytes) + " hex digits (two per data byte)";
        // (bzip2 and the zero run-length encoding have no useful ratio bound: left to Teem.)
        if (!need.empty())
            throw InputError(file, "file length", "at least " + need, std::to_string(have) + " bytes in the data file(s)");
        const bool compressed = enc == nrrdEncodingGzip || enc == nrrdEncodingBzip2;
        // The layout of the data in `file` at `offset`, for the mapped and the streamed reads.
        auto diskLayout = [&](const std::filesystem::path& dataFile, std::uint64_t offset) {
            DiskLayout l;
            l.file = dataFile;
            l.offset = offset;
            l.type = *scalarTypeOf(layout.type);
            l.bigEndian = io.nio->endian == airEndianBig;
            l.size = layout.size;
            l.dims = int(layout.dims);
            l.componentsLast = layout.componentsLast;
            metadataOf(h.n, layout, l.spacing, l.origin, l.names);
            l.source = file;
            if (fullSize) *fullSize = l.size;
            return l;
        };
        // gzip / bzip2 data in one file, no byte skip (Teem skips those bytes of the decompressed
        // data), a known byte order: decompressed once, straight into the region's values
        // (io/StreamedVolume.h), not checked here and then inflated by Teem into a buffer of its own.
        // The rest — several data files (LIST, "%d"), a byte skip, line skip with attached data —
        // and MVR_NO_MMAP=1 (the previous path, for comparisons) go the way below.
        if (compressed && !mappingDisabled() && files.size() == 1 && io.nio->byteSkip == 0 &&
            (!attached || io.nio->lineSkip == 0) &&
            (scalarTypeOf(layout.type)->size == 1 || io.nio->endian == airEndianLittle || io.nio->endian == airEndianBig)) {
            const DiskLayout l =
                diskLayout(files[0], attached ? attachedDataOffset(p) : lineSkipOffset(files[0], io.nio->lineSkip));
            // The region's values are allocated before the stream is read. Where they would be
            // large and the data file compresses suspiciously well (a small file claiming
            // gigabytes), the stream is checked whole first, holding nothing, as before.
            const VolumeSize out = region.resultSize(l.size, file);
            const std::uint64_t outBytes = std::uint64_t(out.voxels()) * std::uint64_t(l.dims) * 4;
            if (outBytes > kStreamPrecheckBytes && bytes / kStreamPrecheckRatio > regularFileSize(l.file)) {
                if (enc == nrrdEncodingGzip) checkGzipData({l.file}, {l.offset}, bytes, p);
                else checkBzip2Data({l.file}, {l.offset}, bytes, p);
            }
            if (enc == nrrdEncodingGzip) {
                GzipDataStream in(l.file, l.offset, p);
                return loadStreamed(l, in, region);
            }
            Bzip2DataStream in(l.file, l.offset, p);
            return loadStreamed(l, in, region);
        }
        if (compressed && io.nio->byteSkip == 0) {
            std::vector<std::uint64_t> offsets;
            for (const std::filesystem::path& f : files)
                offsets.push_back(attached ? attachedDataOffset(p) : lineSkipOffset(f, io.nio->lineSkip));
            if (enc == nrrdEncodingGzip) checkGzipData(files, offsets, bytes, p);
            else checkBzip2Data(files, offsets, bytes, p);
        }
        if (enc == nrrdEncodingAscii) {
            for (const std::filesystem::path& f : files)
                checkAsciiTokens(f, attached ? attachedDataOffset(p) : lineSkipOffset(f, io.nio->lineSkip), p);
        }
        // Raw data in one file at a known offset: mapped (io/MappedVolume.h), the region only.
        if (enc == nrrdEncodingRaw && files.size() == 1 && io.nio->byteSkip >= 0 && !mappingDisabled() &&
            (!attached || (io.nio->lineSkip == 0 && io.nio->byteSkip == 0)))
            return loadMapped(diskLayout(files[0], attached ? attachedDataOffset(p)
                                                             : lineSkipOffset(files[0], io.nio->lineSkip) +
                                                                   std::uint64_t(io.nio->byteSkip)),
                              region);
    }
    auto h = std::make_unique<NrrdHandle>();
    if (nrrdLoad(h->n, file.c_str(), nullptr)) throw InputError(file, "data", "a complete NRRD data section", biffMessage());
    if (!(layoutOf(h->n, file) == layout)) throw InputError(file, "header", "a file that does not change while read", "a changed header");
    if (!h->n->data) throw InputError(file, "data", "voxel data", "none");

    const ScalarType type = *scalarTypeOf(layout.type);
    const std::int64_t voxels = layout.size.voxels(), D = layout.dims;
    std::vector<float> values(std::size_t(voxels * D));
    const auto* src = static_cast<const unsigned char*>(h->n->data);
    // Teem has already converted the data to host byte order.
    if (!layout.componentsLast) {
        decodeToFloat(type, kHostBigEndian, src, values.size(), values.data());
    } else {
        std::vector<float> brick(static_cast<std::size_t>(voxels));
        for (std::int64_t k = 0; k < D; ++k) {
            decodeToFloat(type, kHostBigEndian, src + std::size_t(k * voxels) * std::size_t(type.size), brick.size(), brick.data());
            for (std::int64_t v = 0; v < voxels; ++v) values[std::size_t(v * D + k)] = brick[std::size_t(v)];
        }
    }

    glm::dvec3 spacing(1.0), origin(0.0);
    std::vector<std::string> names;
    metadataOf(h->n, layout, spacing, origin, names);
    h.reset(); // free Teem's copy of the data before the Volume validates ours

    Volume vol(layout.size, int(D), std::move(values), file);
    vol.setSpacing(spacing);
    vol.setOrigin(origin);
    if (!names.empty()) vol.setDimensionNames(std::move(names));
    if (fullSize) *fullSize = vol.size();
    return extractRegion(vol, region);
}

void writeNrrdVolume(const Volume& v, const std::filesystem::path& p, NrrdDataEncoding encoding) {
    const int D = v.dims();
    const unsigned dim = D > 1 ? 4 : 3;
    std::size_t sizes[4];
    int kinds[4];
    double dirs[NRRD_DIM_MAX][NRRD_SPACE_DIM_MAX];
    unsigned a = 0;
    if (D > 1) {
        sizes[a] = std::size_t(D);
        kinds[a] = nrrdKindVector;
        nrrdSpaceVecSetNaN(dirs[a]); // "none": the component axis has no direction
        ++a;
    }
    const int extents[3] = {v.width(), v.height(), v.depth()};
    for (int i = 0; i < 3; ++i, ++a) {
        sizes[a] = std::size_t(extents[i]);
        kinds[a] = nrrdKindSpace;
        for (double& d : dirs[a]) d = 0.0;
        dirs[a][i] = v.spacing()[i];
    }
    const double origin[3] = {v.origin().x, v.origin().y, v.origin().z};

    NrrdHandle h;
    h.ownsData = false; // wraps the Volume's values
    if (nrrdWrap_nva(h.n, const_cast<float*>(v.values().data()), nrrdTypeFloat, dim, sizes) ||
        nrrdSpaceDimensionSet(h.n, 3) || nrrdSpaceOriginSet(h.n, origin))
        throw std::runtime_error(p.string() + ": cannot describe the NRRD: " + biffMessage());
    nrrdAxisInfoSet_nva(h.n, nrrdAxisInfoKind, kinds);
    nrrdAxisInfoSet_nva(h.n, nrrdAxisInfoSpaceDirection, dirs);
    // The dimension names, as `mvr_datasets:={"mvr_datasets": 1, "channels": [...]}` (ChannelNames.h).
    const std::string names = channelNamesJson(v);
    if (!names.empty() && nrrdKeyValueAdd(h.n, kChannelNamesKey, names.c_str()))
        throw std::runtime_error(p.string() + ": cannot store the dimension names: " + biffMessage());

    // Teem writes the header to a string; the data goes through AtomicFile like every writer.
    IoHandle io;
    io.nio->skipData = AIR_TRUE;
    io.nio->skipFormatURL = AIR_TRUE;
    const NrrdEncoding_t* teemEncoding = encoding == NrrdDataEncoding::Gzip    ? nrrdEncodingGzip
                                         : encoding == NrrdDataEncoding::Bzip2 ? nrrdEncodingBzip2
                                                                           : nrrdEncodingRaw;
    if (nrrdIoStateEncodingSet(io.nio, teemEncoding) || nrrdIoStateFormatSet(io.nio, nrrdFormatNRRD))
        throw std::runtime_error(p.string() + ": cannot configure the NRRD writer: " + biffMessage());
    char* header = nullptr;
    if (nrrdStringWrite(&header, h.n, io.nio)) {
        std::free(header);
        throw std::runtime_error(p.string() + ": cannot write the NRRD header: " + biffMessage());
    }
    std::string text = header ? header : "";
    std::free(header);
    // With skipData Teem leaves out the blank line that ends an attached header.
    if (text.size() < 2 || text.compare(text.size() - 2, 2, "\n\n") != 0) text += text.empty() || text.back() != '\n' ? "\n\n" : "\n";
    // The data starts at a multiple of 64 bytes (a comment line pads the header), so a reader can
    // map the floats in place (io/MappedVolume.h needs them 4-byte aligned in the file).
    if (const std::size_t rest = text.size() % 64; rest != 0) {
        std::size_t pad = 64 - rest;
        if (pad < 3) pad += 64; // "#" + at least one character + "\n"
        text.insert(text.size() - 1, "#" + std::string(pad - 2, ' ') + "\n");
    }

    AtomicFile f(p);
    writeBytes(f, text.data(), text.size(), p);
    // The header says "endian: <host>", and the data is written in host order to match.
    const auto* data = reinterpret_cast<const unsigned char*>(v.values().data());
    const std::size_t bytes = v.values().size() * sizeof(float);
    if (encoding == NrrdDataEncoding::Raw) writeBytes(f, data, bytes, p);
    else if (encoding == NrrdDataEncoding::Gzip) writeGzip(f, data, bytes, p);
    else writeBzip2(f, data, bytes, p);
    f.commit();
}

} // namespace mvr::io
