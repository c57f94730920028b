#include "core/io/VolumeIO.h"

#include "core/Error.h"
#include "core/io/NiftiFormat.h"
#include "core/io/Npy.h"
#include "core/io/NrrdFormat.h"
#include "core/io/RawFormat.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace mvr::io {

namespace {

std::string lowerName(const std::filesystem::path& p) {
    std::string s = p.filename().string();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string shapeString(const std::vector<std::int64_t>& shape) {
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

std::vector<std::uint8_t> maskFromNpy(const std::filesystem::path& p, VolumeSize expected) {
    const NpyArray a = readNpy(p);
    const std::vector<std::int64_t> zyx = {expected.z, expected.y, expected.x};
    if (!(a.shape == std::vector<std::int64_t>{expected.voxels()} || a.shape == zyx))
        throw InputError(p.string(), "shape", shapeString({expected.voxels()}) + " or (Z, Y, X) = " + shapeString(zyx),
                         shapeString(a.shape));
    std::vector<std::uint8_t> mask(std::size_t(a.count()));
    for (std::int64_t i = 0; i < a.count(); ++i) {
        const double x = a.value(i);
        if (std::isnan(x)) throw InputError(p.string(), "mask", "numbers (nonzero = masked)", "NaN at element " + std::to_string(i));
        mask[std::size_t(i)] = x != 0.0 ? 1 : 0;
    }
    return mask;
}

} // namespace

VolumeFormat volumeFormatFromPath(const std::filesystem::path& p) {
    const std::string n = lowerName(p);
    if (endsWith(n, ".nii") || endsWith(n, ".nii.gz")) return VolumeFormat::Nifti;
    if (endsWith(n, ".nrrd") || endsWith(n, ".nhdr")) return VolumeFormat::Nrrd;
    if (endsWith(n, ".raw") || endsWith(n, ".bin")) return VolumeFormat::Raw;
    throw InputError(p.string(), "extension", "a volume file (.nii, .nii.gz, .nrrd, .nhdr, .raw, .bin)",
                     p.extension().empty() ? "no extension" : "'" + p.extension().string() + "'");
}

Volume readVolume(const std::filesystem::path& p, VolumeFormat f) { return readVolume(p, VolumeRegion{}, f); }

Volume readVolume(const std::filesystem::path& p, const VolumeRegion& region, VolumeFormat f, VolumeSize* fullSize) {
    if (f == VolumeFormat::Auto) f = volumeFormatFromPath(p);
    switch (f) {
    case VolumeFormat::Nifti: return readNiftiVolume(p, region, fullSize);
    case VolumeFormat::Nrrd: return readNrrdVolume(p, region, fullSize);
    case VolumeFormat::Raw: return readRawVolume(p, region, fullSize);
    case VolumeFormat::Auto: break;
    }
    throw std::logic_error("readVolume: unhandled format");
}

void writeVolume(const Volume& v, const std::filesystem::path& p, VolumeFormat f) {
    if (v.empty()) throw std::invalid_argument(p.string() + ": cannot write an empty volume");
    if (f == VolumeFormat::Auto) f = volumeFormatFromPath(p);
    switch (f) {
    case VolumeFormat::Nifti: return writeNiftiVolume(v, p);
    case VolumeFormat::Nrrd: return writeNrrdVolume(v, p);
    case VolumeFormat::Raw: return writeRawVolume(v, p);
    case VolumeFormat::Auto: break;
    }
    throw std::logic_error("writeVolume: unhandled format");
}

std::vector<std::uint8_t> readMask(const std::filesystem::path& p, VolumeSize expected) {
    if (endsWith(lowerName(p), ".npy")) return maskFromNpy(p, expected);
    try {
        (void)volumeFormatFromPath(p);
    } catch (const InputError&) { // a mask may also be .npy: say so
        throw InputError(p.string(), "extension", "a mask file (.npy, .nii, .nii.gz, .nrrd, .nhdr, .raw, .bin)",
                         p.extension().empty() ? "no extension" : "'" + p.extension().string() + "'");
    }
    const Volume v = readVolume(p);
    if (v.dims() != 1) throw InputError(p.string(), "dims", "1 value per voxel (a mask)", std::to_string(v.dims()));
    if (!(v.size() == expected))
        throw InputError(p.string(), "size",
                         std::to_string(expected.x) + "×" + std::to_string(expected.y) + "×" + std::to_string(expected.z) + " (the volume's size)",
                         std::to_string(v.width()) + "×" + std::to_string(v.height()) + "×" + std::to_string(v.depth()));
    std::vector<std::uint8_t> mask(v.values().size());
    std::transform(v.values().begin(), v.values().end(), mask.begin(), [](float x) { return std::uint8_t(x != 0.f); });
    return mask;
}

void writeMaskNpy(const std::vector<std::uint8_t>& mask, VolumeSize size, const std::filesystem::path& p) {
    if (std::int64_t(mask.size()) != size.voxels())
        throw InputError(p.string(), "mask", std::to_string(size.voxels()) + " entries (one per voxel)", std::to_string(mask.size()));
    std::vector<std::uint8_t> bits(mask.size());
    std::transform(mask.begin(), mask.end(), bits.begin(), [](std::uint8_t m) { return std::uint8_t(m != 0); });
    // (Z, Y, X) in C order is x fastest, the voxel order of Volume.
    writeNpyUint8(p, bits.data(), {size.z, size.y, size.x});
}

} // namespace mvr::io
