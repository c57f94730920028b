// .npy is parsed by hand (no library in Debian): magic, version, a Python-literal header dict
// and C-order data. fortran_order=True is rejected rather than transposed: every producer we
// care about writes C order, and a silent transpose of a wrongly-shaped array hides bugs.
#include "core/io/Npy.h"

#include "core/Error.h"
#include "core/io/BinaryFile.h"
#include "core/io/ByteOrder.h"
#include "core/io/ScalarDecode.h"

#include <cctype>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>

namespace mvr::io {

namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicLen = 6;
// NumPy itself refuses headers over 10000 bytes by default; allow more, but not unbounded.
constexpr std::uint32_t kMaxHeaderLen = 1u << 20;

std::string shapeString(const std::vector<std::int64_t>& shape) {
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i) {
        if (i) s += ", ";
        s += std::to_string(shape[i]);
    }
    if (shape.size() == 1) s += ",";
    return s + ")";
}

// A tiny parser for the header dict: {'key': value, ...} with values that are quoted strings,
// True/False, or tuples of non-negative integers — the only things NumPy writes there.
class HeaderParser {
public:
    HeaderParser(const std::string& text, const std::string& file) : s_(text), file_(file) {}

    struct Value {
        enum Kind { String, Bool, Tuple } kind = String;
        std::string str;
        bool b = false;
        std::vector<std::int64_t> tuple;
    };

    std::map<std::string, Value> parseDict() {
        std::map<std::string, Value> out;
        skipSpace();
        expect('{');
        for (;;) {
            skipSpace();
            if (peek() == '}') { ++pos_; break; }
            std::string key = parseString();
            skipSpace();
            expect(':');
            skipSpace();
            Value v = parseValue();
            if (!out.emplace(key, std::move(v)).second) fail("each key once", "'" + key + "' twice");
            skipSpace();
            if (peek() == ',') { ++pos_; continue; }
            skipSpace();
            expect('}');
            break;
        }
        skipSpace();
        if (pos_ != s_.size()) fail("only spaces and a newline after the dict", "'" + s_.substr(pos_, 20) + "'");
        return out;
    }

private:
    [[noreturn]] void fail(const std::string& expected, const std::string& found) const {
        throw InputError(file_, "header", expected + " (at header offset " + std::to_string(pos_) + ")", found);
    }
    char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
    void skipSpace() {
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    void expect(char c) {
        if (peek() != c) fail(std::string("'") + c + "'", pos_ < s_.size() ? std::string("'") + s_[pos_] + "'" : "end of header");
        ++pos_;
    }
    std::string parseString() {
        const char q = peek();
        if (q != '\'' && q != '"') fail("a quoted string", pos_ < s_.size() ? std::string("'") + q + "'" : "end of header");
        ++pos_;
        std::string out;
        while (pos_ < s_.size() && s_[pos_] != q) {
            if (s_[pos_] == '\\') fail("a plain string", "an escape sequence");
            out += s_[pos_++];
        }
        if (pos_ >= s_.size()) fail("a closing quote", "end of header");
        ++pos_;
        return out;
    }
    std::int64_t parseInt() {
        const std::size_t start = pos_;
        std::int64_t v = 0;
        if (peek() == '-') fail("a non-negative dimension", "a negative one");
        while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) {
            const int d = s_[pos_] - '0';
            if (v > (std::numeric_limits<std::int64_t>::max() - d) / 10) fail("a dimension that fits in 64 bits", "a larger one");
            v = v * 10 + d;
            ++pos_;
        }
        if (pos_ == start) fail("an integer", pos_ < s_.size() ? std::string("'") + s_[pos_] + "'" : "end of header");
        if (peek() == 'L') ++pos_; // Python 2 longs
        return v;
    }
    Value parseValue() {
        Value v;
        const char c = peek();
        if (c == '\'' || c == '"') {
            v.kind = Value::String;
            v.str = parseString();
        } else if (s_.compare(pos_, 4, "True") == 0) {
            v.kind = Value::Bool, v.b = true, pos_ += 4;
        } else if (s_.compare(pos_, 5, "False") == 0) {
            v.kind = Value::Bool, v.b = false, pos_ += 5;
        } else if (c == '(') {
            v.kind = Value::Tuple;
            ++pos_;
            for (;;) {
                skipSpace();
                if (peek() == ')') { ++pos_; break; }
                v.tuple.push_back(parseInt());
                skipSpace();
                if (peek() == ',') { ++pos_; continue; }
                expect(')');
                break;
            }
        } else {
            fail("a string, True, False or a tuple", c ? std::string("'") + c + "'" : "end of header");
        }
        return v;
    }

    const std::string& s_;
    const std::string& file_;
    std::size_t pos_ = 0;
};

template <class A> void parseDescr(const std::string& d, A& a, const std::string& file) {
    auto bad = [&] {
        throw InputError(file, "descr", "a numeric dtype such as '<f4', '>f8', '|u1', '|b1', '<i2'", "'" + d + "'");
    };
    if (d.size() < 3) bad();
    const char order = d[0], kind = d[1];
    int size = 0;
    for (std::size_t i = 2; i < d.size(); ++i) {
        if (!std::isdigit(static_cast<unsigned char>(d[i])) || size > 100) bad();
        size = size * 10 + (d[i] - '0');
    }
    if (!isSupported(ScalarType{kind, size})) bad();
    switch (order) {
    case '<': a.bigEndian = false; break;
    case '>': a.bigEndian = true; break;
    case '=': a.bigEndian = kHostBigEndian; break;
    case '|':
        if (size != 1) bad(); // "not applicable" only makes sense for single bytes
        a.bigEndian = false;
        break;
    default: bad();
    }
    a.kind = kind;
    a.itemSize = size;
}

std::uint32_t readLE(const unsigned char* p, int n) {
    std::uint32_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}

void writeNpy(const std::filesystem::path& p, const std::string& descr, const void* data, std::size_t bytes,
              const std::vector<std::int64_t>& shape) {
    std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shapeString(shape) + ", }";
    // Pad so the data starts on a 64-byte boundary, as NumPy does (aligned memory maps).
    auto total = [&](std::size_t lenField) { return kMagicLen + 2 + lenField + dict.size() + 1; };
    const bool v2 = total(2) + 64 > 65535;
    const std::size_t lenField = v2 ? 4 : 2;
    dict.append((64 - total(lenField) % 64) % 64, ' ');
    dict += '\n';
    std::string head(kMagic, kMagicLen);
    head += char(v2 ? 2 : 1);
    head += char(0);
    const std::size_t hlen = dict.size();
    for (std::size_t i = 0; i < lenField; ++i) head += char((hlen >> (8 * i)) & 0xff);
    head += dict;

    AtomicFile f(p);
    writeBytes(f, head.data(), head.size(), p);
    if (bytes) writeBytes(f, data, bytes, p);
    f.commit();
}

std::int64_t checkedCount(const std::vector<std::int64_t>& shape, const std::filesystem::path& p) {
    std::int64_t n = 1;
    for (const std::int64_t d : shape) {
        if (d < 0) throw InputError(p.string(), "shape", "non-negative dimensions", shapeString(shape));
        if (__builtin_mul_overflow(n, d, &n))
            throw InputError(p.string(), "shape", "an element count that fits in 64 bits", shapeString(shape));
    }
    return n;
}

} // namespace

std::int64_t NpyArray::count() const {
    std::int64_t n = 1;
    for (const std::int64_t d : shape) n *= d;
    return n;
}

double NpyArray::value(std::int64_t i) const {
    return decodeOne(ScalarType{kind, itemSize}, bigEndian, data.data() + std::size_t(i) * std::size_t(itemSize));
}

std::int64_t NpyHeader::count() const {
    std::int64_t n = 1;
    for (const std::int64_t d : shape) n *= d;
    return n;
}

NpyHeader readNpyHeader(const std::filesystem::path& p) {
    const std::string file = p.string();
    const std::uint64_t fileSize = regularFileSize(p);
    unsigned char pre[12] = {};
    if (fileSize < 10) throw InputError(file, "file length", "at least 10 bytes (.npy magic and header length)", std::to_string(fileSize) + " bytes");
    readExact(p, 0, pre, std::size_t(std::min<std::uint64_t>(fileSize, sizeof pre)));
    if (std::memcmp(pre, kMagic, kMagicLen) != 0) throw InputError(file, "magic", "the .npy magic \\x93NUMPY", "other bytes");
    const int major = pre[6], minor = pre[7];
    if (major < 1 || major > 3 || minor != 0)
        throw InputError(file, "version", "1.0, 2.0 or 3.0", std::to_string(major) + "." + std::to_string(minor));
    const int lenField = major == 1 ? 2 : 4;
    if (fileSize < std::uint64_t(8 + lenField))
        throw InputError(file, "header length", std::to_string(lenField) + " bytes", "end of file");
    const std::uint32_t hlen = readLE(pre + 8, lenField);
    if (hlen > kMaxHeaderLen)
        throw InputError(file, "header length", "at most " + std::to_string(kMaxHeaderLen) + " bytes", std::to_string(hlen));
    const std::uint64_t dataOffset = std::uint64_t(8 + lenField) + hlen;
    if (dataOffset > fileSize)
        throw InputError(file, "header", "a header of " + std::to_string(hlen) + " bytes",
                         "a truncated header (file is " + std::to_string(fileSize) + " bytes)");
    std::string header(hlen, '\0');
    readExact(p, std::uint64_t(8 + lenField), header.data(), hlen);
    for (const char c : header)
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t' && c != '\r' && c != '\0')
            throw InputError(file, "header", "a text header", "control characters");
    // Some writers pad with NULs instead of spaces; treat them as padding.
    while (!header.empty() && (header.back() == '\0')) header.pop_back();

    const auto dict = HeaderParser(header, file).parseDict();
    for (const auto& [key, _] : dict)
        if (key != "descr" && key != "fortran_order" && key != "shape")
            throw InputError(file, key, "only the keys descr, fortran_order and shape", "unknown key '" + key + "'");
    auto get = [&](const char* key, HeaderParser::Value::Kind kind, const char* what) -> const HeaderParser::Value& {
        const auto it = dict.find(key);
        if (it == dict.end()) throw InputError(file, key, std::string("a '") + key + "' entry", "none");
        if (it->second.kind != kind) throw InputError(file, key, what, "another type");
        return it->second;
    };
    NpyHeader a;
    a.dataOffset = dataOffset;
    parseDescr(get("descr", HeaderParser::Value::String, "a dtype string such as '<f4'").str, a, file);
    if (get("fortran_order", HeaderParser::Value::Bool, "True or False").b)
        throw InputError(file, "fortran_order", "False (C order; save with numpy.ascontiguousarray)", "True");
    a.shape = get("shape", HeaderParser::Value::Tuple, "a tuple of dimensions").tuple;
    const std::int64_t n = checkedCount(a.shape, p);

    // Compare lengths before allocating: the file size bounds every allocation below.
    std::int64_t bytes = 0;
    if (__builtin_mul_overflow(n, std::int64_t(a.itemSize), &bytes))
        throw InputError(file, "shape", "a data size that fits in 64 bits", shapeString(a.shape));
    if (std::uint64_t(bytes) != fileSize - dataOffset)
        throw InputError(file, "file length",
                         std::to_string(dataOffset + std::uint64_t(bytes)) + " bytes (header + " + std::to_string(n) +
                             " elements of shape " + shapeString(a.shape) + " × " + std::to_string(a.itemSize) + " bytes)",
                         std::to_string(fileSize) + " bytes");
    return a;
}

NpyArray readNpy(const std::filesystem::path& p) {
    const NpyHeader h = readNpyHeader(p);
    NpyArray a;
    a.kind = h.kind;
    a.itemSize = h.itemSize;
    a.bigEndian = h.bigEndian;
    a.shape = h.shape;
    a.data.resize(std::size_t(h.count()) * std::size_t(h.itemSize));
    if (!a.data.empty()) readExact(p, h.dataOffset, a.data.data(), a.data.size());
    return a;
}

void writeNpyFloat32(const std::filesystem::path& p, const float* data, const std::vector<std::int64_t>& shape) {
    const std::int64_t n = checkedCount(shape, p);
    if constexpr (kHostBigEndian) {
        writeNpy(p, ">f4", data, std::size_t(n) * 4, shape);
    } else {
        writeNpy(p, "<f4", data, std::size_t(n) * 4, shape);
    }
}

void writeNpyUint8(const std::filesystem::path& p, const std::uint8_t* data, const std::vector<std::int64_t>& shape) {
    const std::int64_t n = checkedCount(shape, p);
    writeNpy(p, "|u1", data, std::size_t(n), shape);
}

} // namespace mvr::io
