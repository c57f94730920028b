#include "core/io/StreamedVolume.h"

#include "core/io/ScalarDecode.h"

#include <algorithm>
#include <string>
#include <vector>

namespace mvr::io {

namespace {

// Reads exactly n bytes, or reports the stream short (`total` bytes were read before these).
void readFully(ByteStream& in, unsigned char* dst, std::size_t n, std::uint64_t total, std::uint64_t need) {
    std::size_t got = 0;
    while (got < n) {
        const std::size_t r = in.read(dst + got, n - got);
        if (r == 0) in.shortData(total + got, need);
        got += r;
    }
}

} // namespace

Volume loadStreamed(const DiskLayout& l, ByteStream& in, const VolumeRegion& region, const ValueScale* scale) {
    Volume::checkedValueCount(l.size, l.dims, l.source);
    glm::ivec3 lo, hi;
    region.resolve(l.size, lo, hi, l.source);
    const VolumeSize out = region.resultSize(l.size, l.source);
    const std::int64_t D = l.dims, W = l.size.x, H = l.size.y, Z = l.size.z, ts = l.type.size;
    // Output index of each source y and z (-1: not kept), and the kept x's in ascending order.
    std::vector<int> outY(std::size_t(H), -1), outZ(std::size_t(Z), -1), xs(std::size_t(out.x));
    for (int i = 0; i < out.y; ++i) outY[std::size_t(region.keptCoordinate(lo.y, hi.y, i))] = i;
    for (int i = 0; i < out.z; ++i) outZ[std::size_t(region.keptCoordinate(lo.z, hi.z, i))] = i;
    for (int i = 0; i < out.x; ++i) xs[std::size_t(i)] = region.keptCoordinate(lo.x, hi.x, i);

    // A row is W units: a voxel's D values (components first: the Volume's own order) or one value
    // of one component's brick (components last: values[k][z][y][x]). Rows are read in pieces.
    const std::int64_t unit = l.componentsLast ? ts : D * ts;
    const std::int64_t piece = std::max<std::int64_t>(1, std::int64_t(kStreamChunkBytes) / unit);
    const std::int64_t rows = (l.componentsLast ? D : 1) * Z * H;
    const std::int64_t valuesPerUnit = l.componentsLast ? 1 : D;
    std::vector<unsigned char> buf(std::size_t(std::min(piece, W) * unit));
    std::vector<float> run(std::size_t(std::min(piece, W) * valuesPerUnit));
    std::vector<double> dbl(scale ? run.size() : 0);
    std::vector<float> values(std::size_t(out.voxels() * D));
    const std::uint64_t need = l.bytes();
    std::uint64_t total = 0;

    auto decode = [&](const unsigned char* src, std::size_t count, float* dst) {
        if (!scale) return decodeToFloat(l.type, l.bigEndian, src, count, dst);
        decodeToDouble(l.type, l.bigEndian, src, count, dbl.data());
        for (std::size_t i = 0; i < count; ++i)
            dst[i] = toFloatSaturating(scale->scaled ? dbl[i] * scale->slope + scale->inter : dbl[i]);
    };

    for (std::int64_t r = 0; r < rows; ++r) {
        const std::int64_t k = l.componentsLast ? r / (Z * H) : 0, zy = r % (Z * H);
        const int oz = outZ[std::size_t(zy / H)], oy = outY[std::size_t(zy % H)];
        const bool kept = oz >= 0 && oy >= 0;
        float* rowOut = kept ? values.data() + (std::int64_t(oz) * out.y + oy) * out.x * D : nullptr;
        std::size_t xi = 0; // the next kept x (index into xs)
        for (std::int64_t x0 = 0; x0 < W; x0 += piece) {
            const std::int64_t n = std::min(piece, W - x0);
            readFully(in, buf.data(), std::size_t(n * unit), total, need);
            total += std::uint64_t(n * unit);
            if (!kept) continue;
            std::size_t xj = xi; // kept x's in this piece: xs[xi, xj)
            while (xj < xs.size() && xs[xj] < x0 + n) ++xj;
            if (xj == xi) continue;
            const bool contiguous = std::int64_t(xs[xj - 1] - xs[xi]) == std::int64_t(xj - xi - 1);
            if (contiguous) {
                const unsigned char* src = buf.data() + (xs[xi] - x0) * unit;
                const std::size_t count = std::size_t(std::int64_t(xj - xi) * valuesPerUnit);
                if (!l.componentsLast) {
                    decode(src, count, rowOut + std::int64_t(xi) * D);
                } else {
                    decode(src, count, run.data());
                    for (std::size_t i = 0; i < count; ++i) rowOut[std::int64_t(xi + i) * D + k] = run[i];
                }
            } else {
                for (std::size_t i = xi; i < xj; ++i) {
                    const unsigned char* src = buf.data() + (xs[i] - x0) * unit;
                    if (!l.componentsLast) {
                        decode(src, std::size_t(D), rowOut + std::int64_t(i) * D);
                    } else {
                        decode(src, 1, run.data());
                        rowOut[std::int64_t(i) * D + k] = run[0];
                    }
                }
            }
            xi = xj;
        }
    }
    in.finish();
    buf = {};
    return regionVolume(l, region, out, std::move(values));
}

void ByteStream::readPast(std::uint64_t limit) {
    std::vector<unsigned char> scratch(std::size_t(1) << 16);
    for (std::uint64_t past = 0; past <= limit;) {
        const std::size_t got = read(scratch.data(), scratch.size());
        if (got == 0) break;
        past += got;
    }
}

} // namespace mvr::io
