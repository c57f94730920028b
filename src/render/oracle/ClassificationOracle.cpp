#include "render/oracle/ClassificationOracle.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace mvr::oracle {

// ---------------------------------------------------------------------------------------------
// The TF as a function of p.

TfOracle::TfOracle(const TransferFunction& tf) : tf_(tf) {}

bool TfOracle::inside(int region, const glm::dvec2& p) const {
    const TfRegion& r = tf_.regions()[std::size_t(region)];
    if (r.hidden) return false; // a hidden region classifies nothing
    if (r.shape == RegionShape::Rectangle)
        return r.rectMin.x <= p.x && p.x <= r.rectMax.x && r.rectMin.y <= p.y && p.y <= r.rectMax.y;
    // Crossing number (even-odd): walk every edge (a, b) of the closed outline.
    int crossings = 0;
    const std::vector<glm::dvec2>& poly = r.polygon;
    for (std::size_t k = 0; k < poly.size(); ++k) {
        const glm::dvec2 a = poly[k];
        const glm::dvec2 b = poly[(k + 1) % poly.size()];
        const bool aAbove = a.y > p.y, bAbove = b.y > p.y;
        if (aAbove == bAbove) continue;
        const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
        if (p.x < x) ++crossings;
    }
    return crossings % 2 == 1;
}

double TfOracle::gradient(int region, const glm::dvec2& p) const {
    const TfRegion& r = tf_.regions()[std::size_t(region)];
    const AlphaGradient& g = r.gradient;
    if (!g.enabled) return 1.0;
    // Bounding box of the region (rectangle or polygon).
    glm::dvec2 lo = r.rectMin, hi = r.rectMax;
    if (r.shape == RegionShape::Polygon) {
        lo = hi = r.polygon[0];
        for (const glm::dvec2& q : r.polygon) {
            lo.x = std::min(lo.x, q.x), lo.y = std::min(lo.y, q.y);
            hi.x = std::max(hi.x, q.x), hi.y = std::max(hi.y, q.y);
        }
    }
    // Region-local (s, t), t up; the gradient image has its rows downward: image point (s, 1 − t).
    const double s = (p.x - lo.x) / (hi.x - lo.x);
    const double t = (p.y - lo.y) / (hi.y - lo.y);
    double ix = s, iy = 1.0 - t;
    // The image is rotated by θ about its centre (clockwise on screen in the y-down frame);
    // sampling the rotated image = sampling the original at the inversely rotated point.
    const double th = g.rotationDeg * std::numbers::pi / 180.0;
    const double c = g.rotationDeg == 90.0 ? 0.0 : std::cos(th), sn = g.rotationDeg == 90.0 ? 1.0 : std::sin(th);
    const double dx = ix - 0.5, dy = iy - 0.5;
    ix = 0.5 + c * dx + sn * dy;
    iy = 0.5 - sn * dx + c * dy;
    // The crop of the gradient image: width × height of it, centred, shifted by the offsets.
    const double X = g.xOffset + 0.5 - 0.5 * g.width + ix * g.width;
    const double Y = g.yOffset + 0.5 - 0.5 * g.height + iy * g.height;
    if (X < 0.0 || X > 1.0 || Y < 0.0 || Y > 1.0 || std::isnan(X) || std::isnan(Y)) return 0.0;
    if (g.type == GradientType::Radial) {
        const double sigma = 0.166;
        return std::exp(-((X - 0.5) * (X - 0.5) + (Y - 0.5) * (Y - 0.5)) / (2.0 * sigma * sigma));
    }
    const double sigma = 0.117;
    return std::exp(-((X - 0.5) * (X - 0.5)) / (2.0 * sigma * sigma));
}

double TfOracle::alpha(int region, const glm::dvec2& p) const {
    const TfRegion& r = tf_.regions()[std::size_t(region)];
    const double base = tf_.globalAlpha().enabled ? double(tf_.globalAlpha().value) : double(r.color.a);
    return base * gradient(region, p);
}

glm::dvec4 TfOracle::colorAt(const glm::dvec2& p) const {
    // Straight-alpha SourceOver, later regions on top: out = src·αs + dst·αd·(1 − αs), α = αs + αd(1 − αs).
    glm::dvec3 premul(0.0);
    double a = 0.0;
    for (int i = 0; i < regions(); ++i) {
        if (!inside(i, p)) continue;
        const Rgba& c = tf_.regions()[std::size_t(i)].color;
        const double as = alpha(i, p);
        premul = glm::dvec3(c.r, c.g, c.b) * as + premul * (1.0 - as);
        a = as + a * (1.0 - as);
    }
    if (!(a > 0.0)) return glm::dvec4(0.0);
    return glm::dvec4(premul / a, a);
}

int TfOracle::materialAt(const glm::dvec2& p) const {
    int m = 0;
    for (int i = 0; i < regions(); ++i)
        if (inside(i, p)) m = i + 1;
    return m;
}

glm::dvec4 TfOracle::transition(int from, int to) const {
    const MaterialTransitionTable& t = tf_.transitions();
    if (from < 0 || to < 0 || from >= t.order() || to >= t.order()) return glm::dvec4(0.0);
    const Rgba& c = t.at(from, to);
    return {c.r, c.g, c.b, c.a};
}

// ---------------------------------------------------------------------------------------------
// Tables as the GPU samples them.

int nearestTexel(double u, int size) {
    if (std::isnan(u) || u <= 0.0) return 0;
    const double f = std::floor(u * size);
    return f > size - 1 ? size - 1 : int(f);
}

ColorGrid::ColorGrid(const TfOracle& tf, int size) : size_(size), texels_(std::size_t(size) * std::size_t(size)) {
    for (int row = 0; row < size; ++row)
        for (int x = 0; x < size; ++x) {
            const glm::dvec4 c = tf.colorAt({texelCentre(x, size), texelCentre(row, size)});
            texels_[std::size_t(row) * std::size_t(size) + std::size_t(x)] = glm::dvec4(glm::dvec3(c) * c.a, c.a);
        }
}

glm::dvec4 ColorGrid::sample(double u, double v) const {
    // Texel centres at (i + ½)/S; the four around (u, v), clamped at the border.
    const double x = u * size_ - 0.5, y = v * size_ - 0.5;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    auto texel = [&](int i, int j) {
        return premultiplied(std::clamp(i, 0, size_ - 1), std::clamp(j, 0, size_ - 1));
    };
    const glm::dvec4 p = texel(x0, y0) * (1 - fx) * (1 - fy) + texel(x0 + 1, y0) * fx * (1 - fy) +
                         texel(x0, y0 + 1) * (1 - fx) * fy + texel(x0 + 1, y0 + 1) * fx * fy;
    if (!(p.a > 0.0)) return glm::dvec4(0.0);
    return glm::dvec4(glm::dvec3(p) / p.a, p.a);
}

glm::dvec4 ColorGrid::nearest(double u, double v) const {
    const glm::dvec4 p = premultiplied(nearestTexel(u, size_), nearestTexel(v, size_));
    if (!(p.a > 0.0)) return glm::dvec4(0.0);
    return glm::dvec4(glm::dvec3(p) / p.a, p.a);
}

MaterialGrid::MaterialGrid(const TfOracle& tf, int size) : size_(size), ids_(std::size_t(size) * std::size_t(size)) {
    for (int row = 0; row < size; ++row)
        for (int x = 0; x < size; ++x)
            ids_[std::size_t(row) * std::size_t(size) + std::size_t(x)] =
                std::uint8_t(tf.materialAt({texelCentre(x, size), texelCentre(row, size)}));
}

MaterialIdImage toImage(const MaterialGrid& ids) {
    MaterialIdImage img;
    img.size = ids.size();
    img.texels.resize(std::size_t(ids.size()) * std::size_t(ids.size()));
    for (int row = 0; row < ids.size(); ++row)
        for (int x = 0; x < ids.size(); ++x)
            img.texels[std::size_t(row) * std::size_t(ids.size()) + std::size_t(x)] = std::uint8_t(ids.at(x, row));
    return img;
}

TransitionImage transitionImage(const TfOracle& tf) {
    TransitionImage img;
    for (int from = 0; from < TransitionImage::kSize; ++from)
        for (int to = 0; to < TransitionImage::kSize; ++to) {
            const glm::dvec4 c = tf.transition(from, to);
            img.texels[std::size_t(from) * TransitionImage::kSize + std::size_t(to)] =
                Rgba{float(c.r), float(c.g), float(c.b), float(c.a)};
        }
    return img;
}

// ---------------------------------------------------------------------------------------------
// Per-voxel tables.

NormalisedEmbedding::NormalisedEmbedding(const Embedding& e) : e_(e) {
    const ValueSpan xy = e.raw();
    double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    double hi[2] = {-lo[0], -lo[1]};
    for (std::size_t i = 0; i < xy.size(); ++i) {
        lo[i % 2] = std::min(lo[i % 2], double(xy[i]));
        hi[i % 2] = std::max(hi[i % 2], double(xy[i]));
    }
    minX_ = lo[0], minY_ = lo[1];
    spanX_ = hi[0] - lo[0], spanY_ = hi[1] - lo[1];
}

glm::dvec2 NormalisedEmbedding::at(std::int64_t i) const {
    const double x = e_.raw()[std::size_t(2 * i)], y = e_.raw()[std::size_t(2 * i + 1)];
    return {spanX_ > 0 ? (x - minX_) * (1.0 / spanX_) : 0.5, spanY_ > 0 ? (y - minY_) * (1.0 / spanY_) : 0.5};
}

bool voxelMasked(const Volume& v, std::int64_t i) {
    return !v.mask().empty() && v.mask()[std::size_t(i)] != 0;
}

namespace {
std::int64_t voxels(const Volume& v) { return std::int64_t(v.width()) * v.height() * v.depth(); }
} // namespace

std::vector<float> voxelColors(const Volume& v, const Embedding& e, const ColorGrid& tf) {
    const NormalisedEmbedding pos(e);
    std::vector<float> out(std::size_t(voxels(v)) * 4, 0.f);
    for (std::int64_t i = 0; i < voxels(v); ++i) {
        if (voxelMasked(v, i)) continue;
        const glm::dvec2 q = pos.at(i);
        const glm::dvec4 c = tf.premultiplied(nearestTexel(q.x, tf.size()), nearestTexel(q.y, tf.size()));
        for (int k = 0; k < 4; ++k) out[std::size_t(4 * i + k)] = float(c[k]);
    }
    return out;
}

std::vector<float> voxelEmbedding(const Volume& v, const Embedding& e) {
    const NormalisedEmbedding pos(e);
    std::vector<float> out(std::size_t(voxels(v)) * 4, 0.f);
    for (std::int64_t i = 0; i < voxels(v); ++i) {
        if (voxelMasked(v, i)) continue;
        const glm::dvec2 q = pos.at(i);
        out[std::size_t(4 * i)] = float(q.x);
        out[std::size_t(4 * i + 1)] = float(q.y);
        out[std::size_t(4 * i + 2)] = 1.f;
    }
    return out;
}

std::vector<float> voxelChannel(const Volume& v, int channel) {
    std::vector<float> out(std::size_t(voxels(v)) * 2, 0.f);
    for (std::int64_t i = 0; i < voxels(v); ++i) {
        if (voxelMasked(v, i)) continue;
        out[std::size_t(2 * i)] = v.values()[std::size_t(i * v.dims() + channel)];
        out[std::size_t(2 * i + 1)] = 1.f;
    }
    return out;
}

glm::dvec2 channelRange(const Volume& v, int channel) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int pass = 0; pass < 2 && !(lo <= hi); ++pass) // pass 1: every voxel (all masked)
        for (std::int64_t i = 0; i < voxels(v); ++i) {
            if (pass == 0 && voxelMasked(v, i)) continue;
            const double x = v.values()[std::size_t(i * v.dims() + channel)];
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
    return {lo, hi};
}

std::vector<std::uint8_t> voxelMaterials(const Volume& v, const Embedding& e, const MaterialGrid& ids) {
    const NormalisedEmbedding pos(e);
    std::vector<std::uint8_t> out(std::size_t(voxels(v)), 0);
    for (std::int64_t i = 0; i < voxels(v); ++i) {
        if (voxelMasked(v, i)) continue;
        const glm::dvec2 q = pos.at(i);
        out[std::size_t(i)] = std::uint8_t(ids.lookup(q.x, q.y));
    }
    return out;
}

std::vector<std::uint8_t> withoutIsolatedVoxels(const std::vector<std::uint8_t>& ids, const glm::ivec3& size) {
    std::vector<std::uint8_t> out = ids;
    auto id = [&](int x, int y, int z) { return int(ids[std::size_t(x + std::int64_t(size.x) * (y + std::int64_t(size.y) * z))]); };
    static const int kFace[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    for (int z = 0; z < size.z; ++z)
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                std::array<int, 256> count{};
                int neighbours = 0;
                bool same = false;
                for (const auto& f : kFace) {
                    const int nx = x + f[0], ny = y + f[1], nz = z + f[2];
                    if (nx < 0 || ny < 0 || nz < 0 || nx >= size.x || ny >= size.y || nz >= size.z) continue;
                    const int m = id(nx, ny, nz);
                    ++neighbours;
                    ++count[std::size_t(m)];
                    same = same || m == id(x, y, z);
                }
                if (neighbours == 0 || same) continue;
                int best = 0;
                for (int m = 1; m < 256; ++m)
                    if (count[std::size_t(m)] > count[std::size_t(best)]) best = m; // strict: ties keep the lower ID
                out[std::size_t(x + std::int64_t(size.x) * (y + std::int64_t(size.y) * z))] = std::uint8_t(best);
            }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Marching cubes.

glm::ivec3 mcCorner(int c) {
    // Bottom square (z = 0) counter-clockwise from the origin, then the top square above it.
    static const int kSquare[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    return {kSquare[c % 4][0], kSquare[c % 4][1], c / 4};
}

std::array<int, 2> mcEdge(int e) {
    if (e < 4) return {e, (e + 1) % 4};         // bottom ring
    if (e < 8) return {e, 4 + (e - 4 + 1) % 4}; // top ring
    return {e - 8, e - 4};                      // verticals
}

int mcCase(const std::array<int, 8>& corners, int current) {
    int index = 0;
    for (int c = 0; c < 8; ++c)
        if (corners[std::size_t(c)] != current) index += 1 << c;
    return index;
}

int mcCrossedEdges(int index) {
    int mask = 0;
    for (int e = 0; e < 12; ++e) {
        const std::array<int, 2> ends = mcEdge(e);
        if (((index >> ends[0]) & 1) != ((index >> ends[1]) & 1)) mask |= 1 << e;
    }
    return mask;
}

int mcSegmentCrossings(const std::array<std::int8_t, 16>& triangles, const glm::dvec3& a, const glm::dvec3& b) {
    auto mid = [](int e) {
        const std::array<int, 2> ends = mcEdge(e);
        return 0.5 * glm::dvec3(mcCorner(ends[0]) + mcCorner(ends[1]));
    };
    const glm::dvec3 d = b - a;
    int hits = 0;
    for (int k = 0; k + 2 < 16 && triangles[std::size_t(k)] >= 0; k += 3) {
        const glm::dvec3 q0 = mid(triangles[std::size_t(k)]), q1 = mid(triangles[std::size_t(k + 1)]),
                         q2 = mid(triangles[std::size_t(k + 2)]);
        const glm::dvec3 e1 = q1 - q0, e2 = q2 - q0, pv = glm::cross(d, e2);
        const double det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-12) continue;
        const glm::dvec3 tv = a - q0;
        const double u = glm::dot(tv, pv) / det;
        const glm::dvec3 qv = glm::cross(tv, e1);
        const double v = glm::dot(d, qv) / det, t = glm::dot(e2, qv) / det;
        if (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t >= 0.0 && t <= 1.0) ++hits;
    }
    return hits;
}

} // namespace mvr::oracle
