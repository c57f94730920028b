#include "core/io/NiftiFormat.h"
#include "core/io/MappedVolume.h"

#include "core/Error.h"
#include "core/io/AtomicFile.h"
#include "core/io/BinaryFile.h"
#include "core/io/ByteOrder.h"
#include "core/io/ChannelNames.h"
#include "core/io/Extent.h"
#include "core/io/ScalarDecode.h"
#include "core/io/StreamedVolume.h"

#include <nifti2_io.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mvr::io {

namespace {

struct NiftiImageDeleter {
    void operator()(nifti_image* n) const { nifti_image_free(n); }
};
using NiftiImagePtr = std::unique_ptr<nifti_image, NiftiImageDeleter>;

struct FreeDeleter {
    void operator()(void* p) const { std::free(p); }
};

std::optional<ScalarType> scalarTypeOf(int datatype) {
    switch (datatype) {
    case DT_UINT8: return ScalarType{'u', 1};
    case DT_INT8: return ScalarType{'i', 1};
    case DT_INT16: return ScalarType{'i', 2};
    case DT_UINT16: return ScalarType{'u', 2};
    case DT_INT32: return ScalarType{'i', 4};
    case DT_UINT32: return ScalarType{'u', 4};
    case DT_INT64: return ScalarType{'i', 8};
    case DT_UINT64: return ScalarType{'u', 8};
    case DT_FLOAT32: return ScalarType{'f', 4};
    case DT_FLOAT64: return ScalarType{'f', 8};
    default: return std::nullopt;
    }
}

// pixdim is frequently 0 or negative in files from careless writers; the renderer only needs a
// positive scale, so fall back to the magnitude, then to 1.
double usableSpacing(double s) {
    s = std::fabs(s);
    return std::isfinite(s) && s > 0.0 ? s : 1.0;
}

double finiteOr0(double v) { return std::isfinite(v) ? v : 0.0; }

// Streams gzip members into an AtomicFile so .nii.gz output never exists half-written either.
class GzipSink {
public:
    GzipSink(AtomicFile& f, const std::filesystem::path& target) : f_(f), target_(target) {
        if (deflateInit2(&z_, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
            throw std::runtime_error(target_.string() + ": cannot initialise gzip compression");
    }
    ~GzipSink() { deflateEnd(&z_); }
    GzipSink(const GzipSink&) = delete;
    GzipSink& operator=(const GzipSink&) = delete;

    void write(const void* data, std::size_t n) { pump(static_cast<const unsigned char*>(data), n, Z_NO_FLUSH); }
    void finish() { pump(nullptr, 0, Z_FINISH); }

private:
    void pump(const unsigned char* data, std::size_t n, int flush) {
        // zlib takes 32-bit lengths; feed it in pieces.
        do {
            const std::size_t piece = std::min<std::size_t>(n, 1u << 30);
            z_.next_in = const_cast<unsigned char*>(data);
            z_.avail_in = uInt(piece);
            const int mode = piece == n ? flush : Z_NO_FLUSH;
            int rc;
            do {
                z_.next_out = out_;
                z_.avail_out = sizeof out_;
                rc = deflate(&z_, mode);
                if (rc == Z_STREAM_ERROR) throw std::runtime_error(target_.string() + ": gzip compression failed");
                writeBytes(f_, out_, sizeof out_ - z_.avail_out, target_);
            } while (z_.avail_out == 0 || (mode == Z_FINISH && rc != Z_STREAM_END));
            data += piece;
            n -= piece;
        } while (n > 0);
    }

    AtomicFile& f_;
    const std::filesystem::path& target_;
    z_stream z_{};
    unsigned char out_[1 << 16];
};

bool endsWithGz(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".gz";
}

// The channel names mvr's Python tools store in a comment extension (datasets-scripts volume.py:
// JSON {"mvr_datasets": 1, "channels": [...]}); empty when there is none, or it does not fit D.
std::vector<std::string> channelNames(const nifti_image& nim, std::int64_t dims) {
    for (int e = 0; e < nim.num_ext; ++e) {
        const nifti1_extension& x = nim.ext_list[e];
        if (x.ecode != NIFTI_ECODE_COMMENT || !x.edata || x.esize <= 8) continue;
        std::string text(x.edata, std::size_t(x.esize - 8));
        while (!text.empty() && (text.back() == '\0' || text.back() == ' ')) text.pop_back();
        std::vector<std::string> names = parseChannelNames(text, dims);
        if (!names.empty()) return names;
    }
    return {};
}

// nifticlib decides a header's byte order from dim[0] and recurses without end (a stack overflow,
// found by the fuzz run) on a header whose dim[0] is out of [1, 7] in both orders. The header is
// checked here first, in the byte order its sizeof_hdr (348: NIfTI-1, 540: NIfTI-2) gives.
void checkHeaderBeforeNiftiLib(const std::string& file) {
    gzFile g = gzopen(file.c_str(), "rb"); // reads plain files as they are
    if (!g) return;                        // nifticlib says why
    unsigned char h[80] = {};
    const int got = gzread(g, h, sizeof h);
    gzclose(g);
    if (got < 4) return; // "short header read", nifticlib's own check
    auto i32 = [&](int at, bool big) {
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k) v |= std::uint32_t(h[at + (big ? 3 - k : k)]) << (8 * k);
        return std::int32_t(v);
    };
    auto i64 = [&](int at, bool big) {
        std::uint64_t v = 0;
        for (int k = 0; k < 8; ++k) v |= std::uint64_t(h[at + (big ? 7 - k : k)]) << (8 * k);
        return std::int64_t(v);
    };
    auto i16 = [&](int at, bool big) { return std::int16_t(big ? (h[at] << 8 | h[at + 1]) : (h[at + 1] << 8 | h[at])); };
    for (bool big : {false, true}) {
        const std::int32_t size = i32(0, big);
        if (size != 348 && size != 540) continue;
        const std::int64_t dim0 = size == 348 ? (got >= 42 ? i16(40, big) : 1) : (got >= 24 ? i64(16, big) : 1);
        if (dim0 < 1 || dim0 > 7)
            throw InputError(file, "dim[0]", "a dimension count in [1, 7]", std::to_string(dim0));
        return;
    }
    throw InputError(file, "header", "a NIfTI-1 or NIfTI-2 header (sizeof_hdr 348 or 540, in either byte order)",
                     "sizeof_hdr " + std::to_string(i32(0, false)));
}

// The data of a .nii.gz (or of a scaled .nii) through znzlib, for loadStreamed: corrupt and short
// streams are reported with the messages of the whole-file read below.
class ZnzDataStream final : public ByteStream {
public:
    ZnzDataStream(const char* iname, std::uint64_t offset, bool gz) : file_(iname), offset_(offset), gz_(gz) {
        f_ = znzopen(iname, "rb", gz ? 1 : 0);
        if (znz_isnull(f_)) throw InputError(file_, "file", "a readable file", "cannot open: " + errnoText());
        // fseek and gzseek disagree on return values; the position afterwards is what matters.
        znzseek(f_, znz_off_t(offset), SEEK_SET);
        atOffset_ = znztell(f_) == znz_off_t(offset);
    }
    ~ZnzDataStream() override { znzclose(f_); }
    ZnzDataStream(const ZnzDataStream&) = delete;
    ZnzDataStream& operator=(const ZnzDataStream&) = delete;

    std::size_t read(unsigned char* dst, std::size_t n) override {
        if (!atOffset_) return 0;
        const std::size_t want = std::min<std::size_t>(n, std::size_t(1) << 30);
        const std::size_t got = znzread(dst, 1, want, f_);
        // gzread's −1 (a CRC or deflate error) comes back as a huge size_t.
        if (got > want)
            throw InputError(file_, "data", gz_ ? "an intact gzip stream" : "a readable file",
                             gz_ ? "a corrupt gzip stream (CRC or deflate error) after uncompressed byte " +
                                       std::to_string(offset_ + total_)
                                 : "a read error");
        total_ += got;
        return got;
    }
    [[noreturn]] void shortData(std::uint64_t got, std::uint64_t need) override {
        throw InputError(file_, "file length", std::to_string(offset_ + need) + " bytes of (uncompressed) header and data",
                         std::to_string(offset_ + got) + " bytes");
    }
    void finish() override {
        // zlib checks the CRC only when it reaches the trailer: read past the data to get there.
        unsigned char extra[64];
        if (gz_ && znzread(extra, 1, sizeof extra, f_) > sizeof extra)
            throw InputError(file_, "data", "an intact gzip stream",
                             "a corrupt gzip stream (CRC or deflate error) after the " + std::to_string(offset_ + total_) +
                                 " bytes of header and data");
    }

private:
    std::string file_;
    std::uint64_t offset_;
    bool gz_;
    znzFile f_;
    bool atOffset_ = false;
    std::uint64_t total_ = 0;
};

// Reads the whole stream, holding nothing: throws what reading it for the values would.
void checkZnzData(const char* iname, std::uint64_t offset, bool gz, std::uint64_t bytes) {
    ZnzDataStream in(iname, offset, gz);
    std::vector<unsigned char> scratch(std::size_t(1) << 20);
    std::uint64_t total = 0;
    while (total < bytes) {
        const std::size_t got = in.read(scratch.data(), std::size_t(std::min<std::uint64_t>(scratch.size(), bytes - total)));
        if (got == 0) in.shortData(total, bytes);
        total += got;
    }
    in.finish();
}

} // namespace

Volume readNiftiVolume(const std::filesystem::path& p, const VolumeRegion& region, VolumeSize* fullSize) {
    const std::string file = p.string();
    regularFileSize(p); // a clear "no such file" before nifticlib's own message
    checkHeaderBeforeNiftiLib(file);

    // Header only: sizes are validated before nifticlib allocates the data.
    NiftiImagePtr nim(nifti_image_read(file.c_str(), 0));
    if (!nim)
        throw InputError(file, "header", "a valid NIfTI-1 or NIfTI-2 header",
                         "a header nifticlib rejects (its reason is printed on stderr)");

    const std::int64_t ndim = nim->dim[0];
    if (ndim < 1 || ndim > 7) throw InputError(file, "dim[0]", "a dimension count in [1, 7]", std::to_string(ndim));
    std::int64_t d[8];
    for (int i = 1; i < 8; ++i) d[i] = i <= ndim ? nim->dim[i] : 1;
    if (d[6] != 1 || d[7] != 1)
        throw InputError(file, "dim", "at most 5 dimensions", "dim[6] = " + std::to_string(d[6]) + ", dim[7] = " + std::to_string(d[7]));
    std::int64_t dims;
    if (d[5] == 1) dims = d[4];
    else if (d[4] == 1) dims = d[5]; // 5-D vector convention: dim[4] (time) = 1, components in dim[5]
    else
        throw InputError(file, "dim", "4-D X,Y,Z,D or 5-D X,Y,Z,1,D",
                         "dim[4] = " + std::to_string(d[4]) + " and dim[5] = " + std::to_string(d[5]));
    VolumeSize size;
    size.x = checkedExtent(d[1], file, "size.x");
    size.y = checkedExtent(d[2], file, "size.y");
    size.z = checkedExtent(d[3], file, "size.z");
    const std::int64_t n = Volume::checkedValueCount(size, dims, file);

    const auto type = scalarTypeOf(nim->datatype);
    if (!type) {
        const char* name = nifti_datatype_to_string(nim->datatype);
        throw InputError(file, "datatype", "a scalar datatype (uint8, int8, int16, uint16, int32, uint32, int64, uint64, float32, float64)",
                         std::string(name ? name : "unknown") + " (" + std::to_string(nim->datatype) + ")");
    }
    if (nim->nbyper != type->size) throw InputError(file, "bitpix", std::to_string(8 * type->size), std::to_string(8 * nim->nbyper));
    const std::uint64_t bytes = std::uint64_t(n) * std::uint64_t(type->size);

    // The data is read here rather than by nifti_image_load, which silently replaces NaN/Inf
    // floats by 0 — they must be reported, not hidden. znzlib handles .gz transparently.
    if (!nim->iname || nim->iname_offset < 0) throw InputError(file, "vox_offset", "a data offset", "none");
    // A single-file NIfTI has its data after the header and the 4 extension-flag bytes. nifticlib
    // turns an impossible vox_offset (0, negative, NaN, below the header) into 348 / 540, which
    // would read the flag bytes as the first voxel and shift every other one: reject it.
    if (nim->nifti_type == NIFTI_FTYPE_NIFTI1_1 || nim->nifti_type == NIFTI_FTYPE_NIFTI2_1) {
        const std::int64_t minOffset = nim->nifti_type == NIFTI_FTYPE_NIFTI1_1 ? 352 : 544;
        if (nim->iname_offset < minOffset)
            throw InputError(file, "vox_offset", "at least " + std::to_string(minOffset) + " (the header and its extension flags)",
                             "an offset nifticlib read as " + std::to_string(std::int64_t(nim->iname_offset)));
    }
    const bool gz = nifti_is_gzfile(nim->iname);
    if (!gz) {
        const std::uint64_t have = regularFileSize(nim->iname);
        const std::uint64_t need = std::uint64_t(nim->iname_offset) + bytes;
        if (have < need)
            throw InputError(nim->iname, "file length", std::to_string(need) + " bytes (header + W·H·Z·D·" + std::to_string(type->size) + ")",
                             std::to_string(have) + " bytes");
    }
    const bool storedBigEndian = nim->byteorder == 2; // MSB_FIRST, which nifti2_io.h defines only for its own .c

    double slope = nim->scl_slope, inter = nim->scl_inter;
    const bool scaled = std::isfinite(slope) && slope != 0.0 && !(slope == 1.0 && inter == 0.0);
    if (!std::isfinite(inter)) inter = 0.0;
    const std::vector<std::string> names = channelNames(*nim, dims);
    glm::dvec3 spacing(usableSpacing(nim->dx), usableSpacing(nim->dy), usableSpacing(nim->dz));
    glm::dvec3 origin(0.0);
    if (nim->qform_code > 0) origin = {finiteOr0(nim->qoffset_x), finiteOr0(nim->qoffset_y), finiteOr0(nim->qoffset_z)};
    else if (nim->sform_code > 0)
        origin = {finiteOr0(nim->sto_xyz.m[0][3]), finiteOr0(nim->sto_xyz.m[1][3]), finiteOr0(nim->sto_xyz.m[2][3])};

    // The data's layout on disk (each component is a brick of its own: components last).
    auto diskLayout = [&] {
        DiskLayout l;
        l.type = *type;
        l.bigEndian = storedBigEndian;
        l.size = size;
        l.dims = int(dims);
        l.componentsLast = true;
        l.spacing = spacing;
        l.origin = origin;
        l.names = names;
        l.source = file;
        return l;
    };
    // Uncompressed and unscaled: mapped, the region only (io/MappedVolume.h; D = 1 float32 in host
    // order is the mapping itself, the rest is decoded).
    if (!gz && !scaled && !mappingDisabled()) {
        DiskLayout l = diskLayout();
        l.file = nim->iname;
        l.offset = std::uint64_t(nim->iname_offset);
        nim.reset();
        if (fullSize) *fullSize = l.size;
        return loadMapped(l, region);
    }
    // Otherwise (compressed, or scaled): streamed, decompressed once and only the region's values
    // kept (io/StreamedVolume.h). MVR_NO_MMAP=1 keeps the previous whole-file read, for comparisons.
    if (!mappingDisabled()) {
        const DiskLayout l = diskLayout();
        const std::string iname = nim->iname;
        const std::uint64_t offset = std::uint64_t(nim->iname_offset);
        nim.reset();
        if (fullSize) *fullSize = l.size;
        // The region's values are allocated before the stream is read: a small .nii.gz claiming
        // gigabytes is read through once first, holding nothing.
        const VolumeSize out = region.resultSize(l.size, file);
        const std::uint64_t outBytes = std::uint64_t(out.voxels()) * std::uint64_t(l.dims) * 4;
        if (gz && outBytes > (std::uint64_t(64) << 20) && bytes / 32 > regularFileSize(iname))
            checkZnzData(iname.c_str(), offset, gz, bytes);
        ZnzDataStream in(iname.c_str(), offset, gz);
        const ValueScale scale{scaled, slope, inter};
        return loadStreamed(l, in, region, &scale);
    }
    std::vector<unsigned char> raw;
    {
        // Closed on every path (an exception below must not leak the handle and zlib's state).
        struct ZnzCloser {
            znzFile f;
            ~ZnzCloser() {
                if (!znz_isnull(f)) znzclose(f);
            }
        } guard{znzopen(nim->iname, "rb", gz ? 1 : 0)};
        znzFile fp = guard.f;
        if (znz_isnull(fp)) throw InputError(nim->iname, "file", "a readable file", "cannot open: " + errnoText());
        // fseek and gzseek disagree on return values; the position afterwards is what matters.
        znzseek(fp, znz_off_t(nim->iname_offset), SEEK_SET);
        if (znztell(fp) == znz_off_t(nim->iname_offset)) {
            // Grow with the data actually decompressed: a tiny .nii.gz whose header claims
            // gigabytes fails on a short read instead of allocating those gigabytes first.
            constexpr std::size_t kStep = std::size_t(64) << 20;
            if (!gz) raw.reserve(std::size_t(bytes)); // the length check above vouches for it
            while (raw.size() < bytes) {
                const std::size_t want = std::min<std::size_t>(kStep, std::size_t(bytes - raw.size()));
                const std::size_t at = raw.size();
                raw.resize(at + want);
                const std::size_t got = znzread(raw.data() + at, 1, want, fp);
                // gzread's −1 (a CRC or deflate error) comes back as a huge size_t.
                if (got > want)
                    throw InputError(nim->iname, "data", gz ? "an intact gzip stream" : "a readable file",
                                     gz ? "a corrupt gzip stream (CRC or deflate error) after uncompressed byte " +
                                              std::to_string(std::uint64_t(nim->iname_offset) + at)
                                        : "a read error");
                raw.resize(at + got);
                if (got < want) break;
            }
            // zlib checks the CRC only when it reaches the trailer: read past the data to get there.
            unsigned char extra[64];
            if (gz && raw.size() == bytes && znzread(extra, 1, sizeof extra, fp) > sizeof extra)
                throw InputError(nim->iname, "data", "an intact gzip stream",
                                 "a corrupt gzip stream (CRC or deflate error) after the " +
                                     std::to_string(std::uint64_t(nim->iname_offset) + bytes) + " bytes of header and data");
        }
        if (raw.size() != bytes)
            throw InputError(nim->iname, "file length",
                             std::to_string(std::uint64_t(nim->iname_offset) + bytes) + " bytes of (uncompressed) header and data",
                             std::to_string(std::uint64_t(nim->iname_offset) + raw.size()) + " bytes");
    }
    // NIfTI stores each component as its own 3-D brick; interleave to values[v·D + k].
    const std::int64_t voxels = size.voxels();
    const unsigned char* src = raw.data();
    std::vector<float> values(static_cast<std::size_t>(n));
    constexpr std::int64_t kChunk = 1 << 16;
    std::vector<double> buf(std::size_t(std::min(kChunk, voxels)));
    for (std::int64_t k = 0; k < dims; ++k) {
        for (std::int64_t v0 = 0; v0 < voxels; v0 += kChunk) {
            const std::int64_t m = std::min(kChunk, voxels - v0);
            decodeToDouble(*type, storedBigEndian, src + std::size_t(k * voxels + v0) * std::size_t(type->size), std::size_t(m), buf.data());
            for (std::int64_t i = 0; i < m; ++i) {
                const double x = scaled ? buf[std::size_t(i)] * slope + inter : buf[std::size_t(i)];
                values[std::size_t((v0 + i) * dims + k)] = toFloatSaturating(x);
            }
        }
    }
    nim.reset();
    raw = {}; // release the file's copy before the Volume validates ours

    Volume vol(size, int(dims), std::move(values), file);
    vol.setSpacing(spacing);
    vol.setOrigin(origin);
    if (!names.empty()) vol.setDimensionNames(names);
    if (fullSize) *fullSize = vol.size();
    return extractRegion(vol, region);
}

void writeNiftiVolume(const Volume& v, const std::filesystem::path& p) {
    const int D = v.dims();
    const std::int64_t dimArg[8] = {D > 1 ? 4 : 3, v.width(), v.height(), v.depth(), D > 1 ? D : 1, 1, 1, 1};
    const bool nifti1 = std::max({v.width(), v.height(), v.depth(), D}) <= 32767; // NIfTI-1 dims are int16

    // The extension flags, and the dimension names as a comment extension (ChannelNames.h): an
    // int32 size (a multiple of 16, its 8 header bytes included), int32 code, the text, NULs.
    std::string ext(4, '\0');
    if (const std::string names = channelNamesJson(v); !names.empty()) {
        const std::int32_t esize = std::int32_t((8 + names.size() + 1 + 15) / 16 * 16), ecode = NIFTI_ECODE_COMMENT;
        ext[0] = 1;
        ext.append(reinterpret_cast<const char*>(&esize), 4);
        ext.append(reinterpret_cast<const char*>(&ecode), 4);
        ext += names;
        ext.resize(4 + std::size_t(esize), '\0');
    }
    std::string header;
    if (nifti1) {
        std::unique_ptr<nifti_1_header, FreeDeleter> h(nifti_make_new_n1_header(dimArg, DT_FLOAT32));
        if (!h) throw std::runtime_error(p.string() + ": cannot build a NIfTI-1 header");
        for (int i = 0; i < 3; ++i) h->pixdim[i + 1] = float(v.spacing()[i]);
        h->pixdim[0] = 1.f; // qfac
        h->qform_code = NIFTI_XFORM_SCANNER_ANAT;
        h->sform_code = 0;
        h->quatern_b = h->quatern_c = h->quatern_d = 0.f;
        h->qoffset_x = float(v.origin().x);
        h->qoffset_y = float(v.origin().y);
        h->qoffset_z = float(v.origin().z);
        h->scl_slope = 1.f;
        h->scl_inter = 0.f;
        h->vox_offset = float(sizeof(nifti_1_header) + ext.size()); // 352 without names
        std::memcpy(h->magic, "n+1", 4);
        header.assign(reinterpret_cast<const char*>(h.get()), sizeof(nifti_1_header));
        header += ext;
    } else {
        std::unique_ptr<nifti_2_header, FreeDeleter> h(nifti_make_new_n2_header(dimArg, DT_FLOAT32));
        if (!h) throw std::runtime_error(p.string() + ": cannot build a NIfTI-2 header");
        for (int i = 0; i < 3; ++i) h->pixdim[i + 1] = v.spacing()[i];
        h->pixdim[0] = 1.0;
        h->qform_code = NIFTI_XFORM_SCANNER_ANAT;
        h->sform_code = 0;
        h->quatern_b = h->quatern_c = h->quatern_d = 0.0;
        h->qoffset_x = v.origin().x;
        h->qoffset_y = v.origin().y;
        h->qoffset_z = v.origin().z;
        h->scl_slope = 1.0;
        h->scl_inter = 0.0;
        h->vox_offset = std::int64_t(sizeof(nifti_2_header) + ext.size()); // 544 without names
        std::memcpy(h->magic, "n+2\0\r\n\032\n", 8);
        header.assign(reinterpret_cast<const char*>(h.get()), sizeof(nifti_2_header));
        header += ext;
    }

    AtomicFile f(p);
    std::optional<GzipSink> gz;
    if (endsWithGz(p)) gz.emplace(f, p);
    auto put = [&](const void* data, std::size_t n) {
        if (gz) gz->write(data, n);
        else writeBytes(f, data, n, p);
    };
    put(header.data(), header.size());
    // Bricks: one 3-D block per component (the header is host-order, so is the data).
    const std::int64_t voxels = v.voxelCount();
    constexpr std::int64_t kChunk = 1 << 16;
    std::vector<float> buf(std::size_t(std::min(kChunk, voxels)));
    const float* values = v.values().data();
    for (int k = 0; k < D; ++k) {
        for (std::int64_t v0 = 0; v0 < voxels; v0 += kChunk) {
            const std::int64_t m = std::min(kChunk, voxels - v0);
            for (std::int64_t i = 0; i < m; ++i) buf[std::size_t(i)] = values[std::size_t((v0 + i) * D + k)];
            put(buf.data(), std::size_t(m) * sizeof(float));
        }
    }
    if (gz) gz->finish();
    gz.reset();
    f.commit();
}

} // namespace mvr::io
