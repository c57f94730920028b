#include "core/io/RawFormat.h"

#include "core/Error.h"
#include "core/io/AtomicFile.h"
#include "core/io/BinaryFile.h"
#include "core/io/ByteOrder.h"
#include "core/io/Extent.h"
#include "core/io/MappedVolume.h"
#include "core/io/ScalarDecode.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

namespace mvr::io {

namespace {

using nlohmann::json;

constexpr std::uint64_t kMaxSidecarBytes = 1 << 20;
const char* const kKeys[] = {"size", "dims", "dtype", "endian", "spacing", "origin", "dim_names"};

std::string typeOf(const json& j) {
    if (j.is_number_float()) return "the number " + j.dump();
    if (j.is_number()) return "the integer " + j.dump();
    return std::string("a ") + j.type_name();
}

std::int64_t jsonInt(const json& j, const std::string& file, const std::string& field) {
    if (j.is_number_unsigned()) {
        const auto u = j.get<std::uint64_t>();
        if (u > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
            throw InputError(file, field, "an integer that fits in 64 bits", j.dump());
        return std::int64_t(u);
    }
    if (j.is_number_integer()) return j.get<std::int64_t>();
    throw InputError(file, field, "an integer", typeOf(j));
}

glm::dvec3 jsonVec3(const json& j, const std::string& file, const std::string& field, bool positive) {
    if (!j.is_array() || j.size() != 3) throw InputError(file, field, "an array of 3 numbers", j.is_array() ? std::to_string(j.size()) + " entries" : typeOf(j));
    glm::dvec3 v;
    for (int i = 0; i < 3; ++i) {
        const std::string f = field + "[" + std::to_string(i) + "]";
        if (!j[std::size_t(i)].is_number()) throw InputError(file, f, "a number", typeOf(j[std::size_t(i)]));
        v[i] = j[std::size_t(i)].get<double>();
        if (!std::isfinite(v[i]) || (positive && v[i] <= 0.0))
            throw InputError(file, f, positive ? "a finite positive number" : "a finite number", j[std::size_t(i)].dump());
    }
    return v;
}

} // namespace

std::filesystem::path rawSidecarPath(const std::filesystem::path& data) {
    std::filesystem::path s = data;
    s += ".json";
    return s;
}

Volume readRawVolume(const std::filesystem::path& p, const VolumeRegion& region, VolumeSize* fullSize) {
    const std::string file = p.string();
    const std::filesystem::path sidecarPath = rawSidecarPath(p);
    const std::string sidecar = sidecarPath.string();
    std::error_code ec;
    if (!std::filesystem::exists(sidecarPath, ec))
        throw InputError(file, "sidecar", "a JSON sidecar " + sidecar + " describing the raw data", "no such file");
    const std::string text = readWholeFile(sidecarPath, kMaxSidecarBytes);

    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        throw InputError(sidecar, "json", "valid JSON", e.what());
    }
    if (!j.is_object()) throw InputError(sidecar, "json", "a JSON object", typeOf(j));
    for (const auto& item : j.items()) { // (a named key: clang 14 cannot capture a structured binding)
        const std::string key = item.key();
        if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return key == k; }) == std::end(kKeys))
            throw InputError(sidecar, key, "only the keys size, dims, dtype, endian, spacing, origin, dim_names",
                             "unknown key '" + key + "'");
    }

    if (!j.contains("size")) throw InputError(sidecar, "size", "a \"size\": [W, H, Z] entry", "none");
    const json& js = j["size"];
    if (!js.is_array() || js.size() != 3)
        throw InputError(sidecar, "size", "an array [W, H, Z]", js.is_array() ? std::to_string(js.size()) + " entries" : typeOf(js));
    VolumeSize size;
    size.x = checkedExtent(jsonInt(js[0], sidecar, "size.x"), sidecar, "size.x");
    size.y = checkedExtent(jsonInt(js[1], sidecar, "size.y"), sidecar, "size.y");
    size.z = checkedExtent(jsonInt(js[2], sidecar, "size.z"), sidecar, "size.z");
    std::int64_t dims = j.contains("dims") ? jsonInt(j["dims"], sidecar, "dims") : 1;
    const std::int64_t n = Volume::checkedValueCount(size, dims, sidecar); // before any allocation

    if (!j.contains("dtype")) throw InputError(sidecar, "dtype", "a \"dtype\" entry", "none");
    if (!j["dtype"].is_string()) throw InputError(sidecar, "dtype", "a string", typeOf(j["dtype"]));
    const std::string dtypeName = j["dtype"].get<std::string>();
    const auto type = scalarTypeFromName(dtypeName);
    if (!type) throw InputError(sidecar, "dtype", "one of float32, float64, uint8, uint16, int16, int32, uint32", "'" + dtypeName + "'");

    bool bigEndian = false;
    if (j.contains("endian")) {
        const json& je = j["endian"];
        if (!je.is_string() || (je.get<std::string>() != "little" && je.get<std::string>() != "big"))
            // Not je.dump(): it recurses per nesting level (a crafted sidecar overflowed the stack).
            throw InputError(sidecar, "endian", "\"little\" or \"big\"",
                             je.is_string() ? "'" + je.get<std::string>().substr(0, 40) + "'" : typeOf(je));
        bigEndian = je.get<std::string>() == "big";
    }
    const glm::dvec3 spacing = j.contains("spacing") ? jsonVec3(j["spacing"], sidecar, "spacing", true) : glm::dvec3(1.0);
    const glm::dvec3 origin = j.contains("origin") ? jsonVec3(j["origin"], sidecar, "origin", false) : glm::dvec3(0.0);
    std::vector<std::string> names;
    if (j.contains("dim_names")) {
        const json& jn = j["dim_names"];
        if (!jn.is_array() || std::int64_t(jn.size()) != dims)
            throw InputError(sidecar, "dim_names", "an array of " + std::to_string(dims) + " names (one per dimension)",
                             jn.is_array() ? std::to_string(jn.size()) + " entries" : typeOf(jn));
        for (std::size_t k = 0; k < jn.size(); ++k) {
            if (!jn[k].is_string()) throw InputError(sidecar, "dim_names[" + std::to_string(k) + "]", "a string", typeOf(jn[k]));
            names.push_back(jn[k].get<std::string>());
        }
    }

    const std::uint64_t expected = std::uint64_t(n) * std::uint64_t(type->size);
    const std::uint64_t found = regularFileSize(p);
    if (found != expected)
        throw InputError(file, "file length",
                         std::to_string(expected) + " bytes (W·H·Z·D·" + std::to_string(type->size) + " = " +
                             std::to_string(size.x) + "·" + std::to_string(size.y) + "·" + std::to_string(size.z) + "·" +
                             std::to_string(dims) + "·" + std::to_string(type->size) + ")",
                         std::to_string(found) + " bytes");

    if (!mappingDisabled()) {
        DiskLayout l;
        l.file = p;
        l.type = *type;
        l.bigEndian = bigEndian;
        l.size = size;
        l.dims = int(dims);
        l.spacing = spacing;
        l.origin = origin;
        l.names = std::move(names);
        l.source = file;
        if (fullSize) *fullSize = l.size;
        return loadMapped(l, region);
    }
    std::vector<float> values(static_cast<std::size_t>(n));
    std::ifstream in(p, std::ios::binary);
    if (!in) throw InputError(file, "file", "a readable file", "cannot open: " + errnoText());
    if (*type == ScalarType{'f', 4} && bigEndian == kHostBigEndian) {
        in.read(reinterpret_cast<char*>(values.data()), std::streamsize(expected));
        if (!in) throw InputError(file, "file length", std::to_string(expected) + " bytes", "a read error");
    } else {
        // Decode in bounded chunks so the file is never held twice in memory.
        constexpr std::size_t kChunkItems = 1 << 18;
        std::vector<unsigned char> buf;
        for (std::size_t i = 0; i < values.size(); i += kChunkItems) {
            const std::size_t count = std::min(kChunkItems, values.size() - i);
            buf.resize(count * std::size_t(type->size));
            in.read(reinterpret_cast<char*>(buf.data()), std::streamsize(buf.size()));
            if (!in) throw InputError(file, "file length", std::to_string(expected) + " bytes", "a read error");
            decodeToFloat(*type, bigEndian, buf.data(), count, values.data() + i);
        }
    }
    Volume v(size, int(dims), std::move(values), file);
    v.setSpacing(spacing);
    v.setOrigin(origin);
    v.setDimensionNames(std::move(names));
    if (fullSize) *fullSize = v.size();
    return extractRegion(v, region);
}

void writeRawVolume(const Volume& v, const std::filesystem::path& p) {
    json j;
    j["size"] = {v.width(), v.height(), v.depth()};
    j["dims"] = v.dims();
    j["dtype"] = "float32";
    j["endian"] = "little";
    j["spacing"] = {v.spacing().x, v.spacing().y, v.spacing().z};
    j["origin"] = {v.origin().x, v.origin().y, v.origin().z};
    if (!v.dimensionNames().empty()) j["dim_names"] = v.dimensionNames();
    const std::string sidecarText = j.dump(2) + "\n";

    const std::filesystem::path sidecarPath = rawSidecarPath(p);
    AtomicFile data(p), sidecar(sidecarPath);
    writeFloat32LE(data, v.values().data(), v.values().size(), p);
    writeBytes(sidecar, sidecarText.data(), sidecarText.size(), sidecarPath);
    // Data first: a reader pairing new data with an old sidecar fails the length check loudly.
    data.commit();
    sidecar.commit();
}

} // namespace mvr::io
