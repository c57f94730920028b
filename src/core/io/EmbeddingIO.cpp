#include "core/io/EmbeddingIO.h"

#include "core/Error.h"
#include "core/io/AtomicFile.h"
#include "core/io/BinaryFile.h"
#include "core/io/ByteOrder.h"
#include "core/io/MappedFile.h"
#include "core/io/MappedVolume.h"
#include "core/io/Npy.h"
#include "core/io/ScalarDecode.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

namespace mvr::io {

namespace {

// CSV text is held in memory whole; 4 GiB is far beyond any embedding of one point per voxel
// that fits the renderer's limits, and keeps a wrong path from exhausting memory.
constexpr std::uint64_t kMaxCsvBytes = std::uint64_t(4) << 30;

std::string lowerExtension(const std::filesystem::path& p) {
    std::string s = p.extension().string();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

void checkCount(const std::filesystem::path& p, std::int64_t n, std::int64_t expectedN) {
    if (expectedN >= 0 && n != expectedN)
        throw InputError(p.string(), "N", std::to_string(expectedN) + " points (one per voxel)", std::to_string(n) + " points");
}

std::string shapeString(const std::vector<std::int64_t>& shape) {
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

// Native float32 (little-endian on this host) at a 4-byte aligned offset: the positions can be
// the file's pages themselves, without a copy (MVR_NO_MMAP=1 reads them into RAM instead).
bool mapsWithoutCopy(ScalarType t, bool bigEndian, std::uint64_t offset) {
    return !mappingDisabled() && t == ScalarType{'f', 4} && bigEndian == kHostBigEndian && offset % alignof(float) == 0;
}

Embedding mappedEmbedding(const std::filesystem::path& p, std::uint64_t offset, std::size_t count) {
    auto file = std::make_shared<const MappedFile>(p);
    if (file->size() < offset || (file->size() - offset) / 4 < count)
        throw InputError(p.string(), "file length", std::to_string(offset + 4 * std::uint64_t(count)) + " bytes",
                         std::to_string(file->size()) + " bytes (the file changed while read)");
    return Embedding(mappedFloats(std::move(file), offset, count), p.string());
}

Embedding readNpyEmbedding(const std::filesystem::path& p, std::int64_t expectedN) {
    const NpyHeader h = readNpyHeader(p); // the file's length checked against the shape
    if (h.shape.size() != 2 || h.shape[1] != 2) throw InputError(p.string(), "shape", "(N, 2)", shapeString(h.shape));
    if (h.kind != 'f' || (h.itemSize != 4 && h.itemSize != 8))
        throw InputError(p.string(), "dtype", "float32 or float64", scalarTypeName(ScalarType{h.kind, h.itemSize}));
    checkCount(p, h.shape[0], expectedN);
    const ScalarType t{h.kind, h.itemSize};
    if (mapsWithoutCopy(t, h.bigEndian, h.dataOffset)) return mappedEmbedding(p, h.dataOffset, std::size_t(h.count()));
    const NpyArray a = readNpy(p);
    std::vector<float> xy(std::size_t(a.count()));
    decodeToFloat(t, a.bigEndian, a.data.data(), xy.size(), xy.data());
    return Embedding(std::move(xy), p.string());
}

Embedding readF32Embedding(const std::filesystem::path& p, std::int64_t expectedN) {
    const std::uint64_t size = regularFileSize(p);
    if (size % 8 != 0)
        throw InputError(p.string(), "file length", "a multiple of 8 bytes (little-endian float32 x, y pairs)",
                         std::to_string(size) + " bytes");
    checkCount(p, std::int64_t(size / 8), expectedN); // before allocating
    if (size > 0 && mapsWithoutCopy(ScalarType{'f', 4}, false, 0)) return mappedEmbedding(p, 0, std::size_t(size / 4));
    std::vector<float> xy(std::size_t(size / 4));
    if (size) readExact(p, 0, xy.data(), std::size_t(size));
    if constexpr (kHostBigEndian) swapBytes(reinterpret_cast<unsigned char*>(xy.data()), 4, xy.size());
    return Embedding(std::move(xy), p.string());
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

// Splits one CSV line into cells. The separator is ',' if the line has one, else ';', else runs
// of whitespace, so "1, 2", "1;2" and "1 2" all work without a global dialect setting.
std::vector<std::string_view> splitCells(std::string_view line) {
    std::vector<std::string_view> cells;
    const char sep = line.find(',') != std::string_view::npos ? ',' : line.find(';') != std::string_view::npos ? ';' : '\0';
    if (sep) {
        std::size_t start = 0;
        for (;;) {
            const std::size_t at = line.find(sep, start);
            cells.push_back(trim(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start)));
            if (at == std::string_view::npos) break;
            start = at + 1;
        }
    } else {
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
            const std::size_t start = i;
            while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
            if (i > start) cells.push_back(line.substr(start, i - start));
        }
    }
    return cells;
}

// A decimal number in float range; nullopt for text, NaN/Inf spellings and out-of-range values.
bool parseNumber(std::string_view cell, double& out) {
    if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
    if (cell.empty()) return false;
    const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), out);
    return r.ec == std::errc() && r.ptr == cell.data() + cell.size();
}

Embedding readCsvEmbedding(const std::filesystem::path& p, std::int64_t expectedN) {
    const std::string text = readWholeFile(p, kMaxCsvBytes);
    std::string_view rest(text);
    if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3); // UTF-8 byte-order mark
    std::vector<float> xy;
    std::int64_t lineNo = 0;
    bool seenData = false, seenHeader = false;
    while (!rest.empty()) {
        const std::size_t nl = rest.find('\n');
        const std::string_view raw = rest.substr(0, nl);
        rest.remove_prefix(nl == std::string_view::npos ? rest.size() : nl + 1);
        ++lineNo;
        const std::string_view line = trim(raw);
        if (line.empty() || line.front() == '#') continue;
        const auto cells = splitCells(line);
        const std::string where = "line " + std::to_string(lineNo);
        double v[2] = {0, 0};
        const bool numeric = cells.size() == 2 && parseNumber(cells[0], v[0]) && parseNumber(cells[1], v[1]);
        // The first non-empty line may be a header: names, none of them starting like a number
        // (a first data row with a bad number, such as 1e400, is an error like on any other line).
        const bool names = std::none_of(cells.begin(), cells.end(), [](std::string_view c) {
            return c.empty() || std::strchr("0123456789+-.", c.front()) != nullptr;
        });
        if (!numeric && names && !seenData && !seenHeader) {
            seenHeader = true;
            continue;
        }
        if (cells.size() != 2)
            throw InputError(p.string(), where, "2 columns (x, y)", std::to_string(cells.size()) + " columns: '" + std::string(line.substr(0, 60)) + "'");
        for (int c = 0; c < 2; ++c) {
            const std::string col = where + ", column " + std::to_string(c + 1);
            if (!parseNumber(cells[std::size_t(c)], v[c]))
                throw InputError(p.string(), col, "a number", "'" + std::string(cells[std::size_t(c)].substr(0, 40)) + "'");
            if (!std::isfinite(v[c]) || std::fabs(v[c]) > double(std::numeric_limits<float>::max()))
                throw InputError(p.string(), col, "a finite float32 value", std::string(cells[std::size_t(c)].substr(0, 40)));
            xy.push_back(float(v[c]));
        }
        seenData = true;
    }
    if (xy.empty()) throw InputError(p.string(), "positions", "at least one x, y row", "none");
    checkCount(p, std::int64_t(xy.size() / 2), expectedN);
    return Embedding(std::move(xy), p.string());
}

} // namespace

Embedding readEmbedding(const std::filesystem::path& p, std::int64_t expectedN) {
    const std::string ext = lowerExtension(p);
    if (ext == ".npy") return readNpyEmbedding(p, expectedN);
    if (ext == ".csv") return readCsvEmbedding(p, expectedN);
    if (ext == ".f32" || ext == ".raw" || ext == ".bin") return readF32Embedding(p, expectedN);
    throw InputError(p.string(), "extension", "an embedding file (.npy, .csv, .f32, .raw, .bin)",
                     ext.empty() ? "no extension" : "'" + ext + "'");
}

void writeEmbedding(const Embedding& e, const std::filesystem::path& p) {
    const std::string ext = lowerExtension(p);
    const ValueSpan xy = e.raw();
    if (ext == ".npy") {
        writeNpyFloat32(p, xy.data(), {e.size(), 2});
    } else if (ext == ".f32") {
        AtomicFile f(p);
        writeFloat32LE(f, xy.data(), xy.size(), p);
        f.commit();
    } else if (ext == ".csv") {
        AtomicFile f(p);
        std::string out = "x,y\n";
        char buf[64];
        // Shortest round-trip text, so read(write(e)) is bit-exact.
        for (std::size_t i = 0; i < xy.size(); i += 2) {
            for (int c = 0; c < 2; ++c) {
                const auto r = std::to_chars(buf, buf + sizeof buf, xy[i + std::size_t(c)]);
                out.append(buf, r.ptr);
                out += c ? '\n' : ',';
            }
            if (out.size() > (1u << 20)) {
                writeBytes(f, out.data(), out.size(), p);
                out.clear();
            }
        }
        writeBytes(f, out.data(), out.size(), p);
        f.commit();
    } else {
        throw InputError(p.string(), "extension", "an embedding file to write (.npy, .csv, .f32)",
                         ext.empty() ? "no extension" : "'" + ext + "'");
    }
}

} // namespace mvr::io
