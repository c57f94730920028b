#include "core/derived/SurfaceNets.h"

#include "core/Error.h"

#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mvr {

glm::vec3 SurfaceNet::vertex(const glm::ivec3& c) const {
    const std::size_t i = std::size_t(4 * index(c));
    return {vertices[i], vertices[i + 1], vertices[i + 2]};
}

glm::vec3 SurfaceNet::normal(const glm::ivec3& c) const {
    const std::size_t i = std::size_t(4 * index(c));
    return {normals[i], normals[i + 1], normals[i + 2]};
}

std::int64_t surfaceNetBytes(VolumeSize s) {
    return (std::int64_t(s.x) + 1) * (std::int64_t(s.y) + 1) * (std::int64_t(s.z) + 1) * 24;
}

namespace surfacenet {

glm::ivec3 edgeLowVoxel(const glm::ivec3& cube, int k) {
    const int a = edgeAxis(k), b = (a + 1) % 3, c = (a + 2) % 3;
    glm::ivec3 v = cube;
    v[b] += k & 1;
    v[c] += (k >> 1) & 1;
    return v;
}

std::array<glm::ivec3, 4> quadCubes(const glm::ivec3& v, int a) {
    glm::ivec3 eb(0), ec(0);
    eb[(a + 1) % 3] = 1;
    ec[(a + 2) % 3] = 1;
    return {v - eb - ec, v - ec, v, v - eb};
}

std::array<int, 2> faceMaterials(const std::vector<std::uint8_t>& ids, VolumeSize s, const glm::ivec3& cube, int k) {
    const glm::ivec3 hi(s.x - 1, s.y - 1, s.z - 1);
    auto at = [&](glm::ivec3 v) {
        v = glm::clamp(v, glm::ivec3(0), hi);
        return int(ids[std::size_t(v.x + std::int64_t(s.x) * (v.y + std::int64_t(s.y) * v.z))]);
    };
    const glm::ivec3 v = edgeLowVoxel(cube, k);
    glm::ivec3 e(0);
    e[edgeAxis(k)] = 1;
    return {at(v), at(v + e)};
}

} // namespace surfacenet

namespace {

using namespace surfacenet;

float toHalf(float x) { return glm::unpackHalf1x16(glm::packHalf1x16(x)); }

} // namespace

SurfaceNet extractSurfaceNet(const std::vector<std::uint8_t>& ids, VolumeSize size, int smoothing) {
    if (size.x < 1 || size.y < 1 || size.z < 1 || ids.size() != std::size_t(size.x) * size.y * size.z)
        throw std::invalid_argument("extractSurfaceNet: " + std::to_string(ids.size()) +
                                    " material IDs for a volume of " + std::to_string(size.x) + "×" +
                                    std::to_string(size.y) + "×" + std::to_string(size.z));
    if (smoothing < 0 || smoothing > kSurfaceNetMaxSmoothing)
        throw std::invalid_argument("extractSurfaceNet: smoothing " + std::to_string(smoothing) + " outside [0, " +
                                    std::to_string(kSurfaceNetMaxSmoothing) + "]");
    const std::int64_t bytes = surfaceNetBytes(size);
    if (bytes > kSurfaceNetMaxBytes)
        throw InputError("<volume>", "size",
                         "a volume whose surface-net textures fit in " + std::to_string(kSurfaceNetMaxBytes >> 20) +
                             " MiB (24 bytes per cube, (W+1)(H+1)(D+1) cubes)",
                         std::to_string(size.x) + "×" + std::to_string(size.y) + "×" + std::to_string(size.z) +
                             " needs " + std::to_string(bytes >> 20) + " MiB");

    SurfaceNet net;
    net.volume = size;
    net.cells = {size.x + 1, size.y + 1, size.z + 1};
    net.smoothing = smoothing;
    const std::int64_t nc = net.cubeCount();
    net.vertices.assign(std::size_t(4 * nc), 0.f);
    net.normals.assign(std::size_t(4 * nc), 0.f);
    const glm::ivec3 vs(size.x, size.y, size.z);
    auto voxel = [&](const glm::ivec3& v) {
        return std::int64_t(v.x) + std::int64_t(size.x) * (v.y + std::int64_t(size.y) * v.z);
    };

    // Crossed edges on the voxel grid: bit a of voxel v when v and v + e_a differ (both inside).
    std::vector<std::uint8_t> crossed(ids.size(), 0);
    for (int z = 0; z < size.z; ++z)
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                const std::int64_t i = voxel({x, y, z});
                std::uint8_t f = 0;
                if (x + 1 < size.x && ids[std::size_t(i)] != ids[std::size_t(i + 1)]) f |= 1;
                if (y + 1 < size.y && ids[std::size_t(i)] != ids[std::size_t(i + size.x)]) f |= 2;
                if (z + 1 < size.z && ids[std::size_t(i)] != ids[std::size_t(i + std::int64_t(size.x) * size.y)])
                    f |= 4;
                crossed[std::size_t(i)] = f;
            }
    // Each crossed edge sets its bit in the four cubes around it (ring position j holds the edge
    // with offsets (1,1), (0,1), (0,0), (1,0) along (b, c): bit 4a + 3, 2, 0, 1).
    std::vector<std::uint16_t> patterns(std::size_t(nc), 0);
    static constexpr int kRingBit[4] = {3, 2, 0, 1};
    for (int z = 0; z < size.z; ++z)
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                const std::uint8_t f = crossed[std::size_t(voxel({x, y, z}))];
                if (!f) continue;
                for (int a = 0; a < 3; ++a) {
                    if (!(f >> a & 1)) continue;
                    const auto ring = quadCubes({x, y, z}, a);
                    for (int j = 0; j < 4; ++j)
                        patterns[std::size_t(net.index(ring[std::size_t(j)]))] |= std::uint16_t(1 << (4 * a + kRingBit[j]));
                }
            }

    // The surface cubes and their links (bit 2·axis + (sign > 0): the face neighbour).
    std::vector<glm::ivec3> cubes;
    std::vector<std::uint8_t> links;
    for (int z = -1; z < size.z; ++z)
        for (int y = -1; y < size.y; ++y)
            for (int x = -1; x < size.x; ++x) {
                const glm::ivec3 c(x, y, z);
                const int pattern = patterns[std::size_t(net.index(c))];
                if (!pattern) continue;
                std::uint8_t link = 0;
                for (int k = 0; k < 12; ++k) {
                    if (!(pattern >> k & 1)) continue;
                    const int a = edgeAxis(k), b = (a + 1) % 3, cc = (a + 2) % 3;
                    link |= std::uint8_t(1 << (2 * b + (k & 1)));
                    link |= std::uint8_t(1 << (2 * cc + ((k >> 1) & 1)));
                }
                net.vertices[std::size_t(4 * net.index(c) + 3)] = float(pattern);
                cubes.push_back(c);
                links.push_back(link);
            }
    net.surfaceCubes = std::int64_t(cubes.size());

    auto constrain = [&](const glm::ivec3& c, glm::dvec3 p) {
        for (int i = 0; i < 3; ++i) {
            if (c[i] < 0) p[i] = 0.0;
            else if (c[i] >= vs[i] - 1) p[i] = vs[i];
            else p[i] = std::clamp(p[i], c[i] + 0.5, c[i] + 1.5);
        }
        return p;
    };
    auto setVertex = [&](std::vector<float>& out, const glm::ivec3& c, const glm::dvec3& p) {
        const std::size_t i = std::size_t(4 * net.index(c));
        out[i] = float(p.x);
        out[i + 1] = float(p.y);
        out[i + 2] = float(p.z);
    };
    const std::int64_t n = std::int64_t(cubes.size());
    for (std::int64_t s = 0; s < n; ++s) {
        const glm::ivec3 c = cubes[std::size_t(s)];
        const int pattern = net.pattern(c);
        glm::dvec3 sum(0.0);
        int count = 0;
        for (int k = 0; k < 12; ++k) {
            if (!(pattern >> k & 1)) continue;
            glm::dvec3 mid = glm::dvec3(edgeLowVoxel(c, k)) + 0.5;
            mid[edgeAxis(k)] += 0.5;
            sum += mid;
            ++count;
        }
        setVertex(net.vertices, c, constrain(c, sum / double(count)));
    }
    std::vector<float> next = net.vertices;
    for (int it = 0; it < smoothing; ++it) {
        for (std::int64_t s = 0; s < n; ++s) {
            const glm::ivec3 c = cubes[std::size_t(s)];
            glm::dvec3 sum(0.0);
            int count = 0;
            for (int bit = 0; bit < 6; ++bit) {
                if (!(links[std::size_t(s)] >> bit & 1)) continue;
                glm::ivec3 nb = c;
                nb[bit / 2] += (bit & 1) ? 1 : -1;
                sum += glm::dvec3(net.vertex(nb));
                ++count;
            }
            const glm::dvec3 p(net.vertex(c));
            setVertex(next, c, constrain(c, 0.5 * p + 0.5 * (sum / double(count))));
        }
        std::swap(net.vertices, next);
    }
    std::vector<float>().swap(next);

    // Normals: the quads' vector areas, each towards its higher material ID.
    for (std::int64_t s = 0; s < n; ++s) {
        const glm::ivec3 c = cubes[std::size_t(s)];
        const int pattern = net.pattern(c);
        glm::dvec3 sum(0.0);
        for (int k = 0; k < 12; ++k) {
            if (!(pattern >> k & 1)) continue;
            const int a = edgeAxis(k);
            const glm::ivec3 v = edgeLowVoxel(c, k);
            const auto ring = quadCubes(v, a);
            glm::dvec3 q[4];
            for (int j = 0; j < 4; ++j) q[j] = glm::dvec3(net.vertex(ring[std::size_t(j)]));
            glm::dvec3 area = glm::cross(q[2] - q[0], q[3] - q[1]);
            glm::ivec3 e(0);
            e[a] = 1;
            if (ids[std::size_t(voxel(v + e))] < ids[std::size_t(voxel(v))]) area = -area;
            sum += area;
        }
        const double len = glm::length(sum);
        if (!(len > 1e-12)) continue;
        const glm::dvec3 u = sum / len;
        const std::size_t i = std::size_t(4 * net.index(c));
        net.normals[i] = toHalf(float(u.x));
        net.normals[i + 1] = toHalf(float(u.y));
        net.normals[i + 2] = toHalf(float(u.z));
    }
    return net;
}

} // namespace mvr
