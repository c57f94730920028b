#include "render/MaterialReference.h"

#include "render/LinearSample.h"
#include "render/OracleTriangleHits.h"
#include "render/oracle/ClassificationOracle.h"

#include "core/Error.h"
#include "core/MarchingCubesTables.h"
#include "core/RayGeometry.h"
#include "core/derived/MaterialCleanup.h"
#include "core/derived/VoxelTables.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace mvr {

namespace material {

namespace {
constexpr float kParallelEpsF = 1e-7f; // ray_setup.glsl kParallelEps
}

void Dda::init(const glm::vec3& p0, const glm::vec3& dir, float length, float offset) {
    t = 0.f;
    len = length;
    axis = -1;
    for (int i = 0; i < 3; ++i) {
        const float x = p0[i] - offset;
        if (std::abs(dir[i]) < kParallelEpsF) {
            cell[i] = int(std::floor(x));
            stepDir[i] = 0;
            tNext[i] = kFar;
            tDelta[i] = kFar;
        } else if (dir[i] > 0.f) {
            const float c = std::floor(x);
            cell[i] = int(c);
            stepDir[i] = 1;
            tDelta[i] = 1.f / dir[i];
            tNext[i] = (c + 1.f - x) / dir[i];
        } else {
            const float c = std::ceil(x) - 1.f;
            cell[i] = int(c);
            stepDir[i] = -1;
            tDelta[i] = -1.f / dir[i];
            tNext[i] = (c - x) / dir[i];
        }
        if (tNext[i] < kMinSegment) {
            cell[i] += stepDir[i];
            tNext[i] += tDelta[i];
        }
    }
}

float Dda::segmentEnd() const {
    const float tn = std::min(tNext.x, std::min(tNext.y, tNext.z));
    return tn >= len - kMinSegment ? len : tn;
}

void Dda::advance() {
    const float tn = std::min(tNext.x, std::min(tNext.y, tNext.z));
    axis = tNext.x <= tn ? 0 : (tNext.y <= tn ? 1 : 2);
    for (int i = 0; i < 3; ++i) {
        if (tNext[i] <= tn + kMinSegment) {
            cell[i] += stepDir[i];
            tNext[i] += tDelta[i];
        }
    }
    t = tn;
}

glm::dvec3 Dda::faceNormal(const glm::dvec3& fallback) const {
    if (axis < 0) return fallback;
    glm::dvec3 n(0.0);
    n[axis] = -double(stepDir[axis]);
    return n;
}

void orthonormalBasis(const glm::dvec3& d, glm::dvec3& e1, glm::dvec3& e2) {
    const double s = d.z >= 0.0 ? 1.0 : -1.0;
    const double a = -1.0 / (s + d.z);
    const double b = d.x * d.y * a;
    e1 = {1.0 + s * d.x * d.x * a, s * b, -s * d.x};
    e2 = {b, s + d.y * d.y * a, -d.y};
}

glm::dvec3 probeDirection(const glm::dvec3& e1, const glm::dvec3& e2, int k) {
    if (k == 0) return e1;
    return -0.5 * e1 + (k == 1 ? 0.8660254037844386 : -0.8660254037844386) * e2;
}

glm::dvec3 phongHeadlight(const glm::dvec3& c, const glm::dvec3& pos, const glm::dvec3& n, const glm::dvec3& eye,
                          const glm::dvec3& k) {
    const glm::dvec3 toEye = eye - pos;
    const double d = glm::length(toEye);
    const glm::dvec3 l = d > 1e-6 ? toEye / d : n;
    const double nl = std::max(glm::dot(n, l), 0.0);
    const glm::dvec3 refl = glm::reflect(-l, n);
    const double s = std::pow(std::max(glm::dot(l, refl), 0.0), k.z);
    return glm::clamp(k.x * c + k.y * nl * c + glm::dvec3(s), 0.0, 1.0);
}

std::optional<glm::dvec3> findSurface(const MaterialFn& materialAt, glm::dvec3 low, const glm::dvec3& stepVec,
                                      int iterations, double bias) {
    const int mLow = materialAt(low);
    glm::dvec3 high = low + stepVec;
    int mHigh = materialAt(high);
    for (int k = 0; k < 5 && mHigh == mLow; ++k) {
        high += stepVec;
        mHigh = materialAt(high);
    }
    if (mHigh == mLow) return std::nullopt;
    for (int i = 0; i < iterations; ++i) {
        const glm::dvec3 mid = low + bias * (high - low);
        if (materialAt(mid) != mLow) high = mid;
        else low = mid;
    }
    return 0.5 * (low + high);
}

std::optional<glm::dvec3> estimateNormal(const MaterialFn& materialAt, const MaterialFn& nnMaterial, bool clutter,
                                         const glm::dvec3& surfacePos, const glm::dvec3& dir, double stepLen,
                                         int cur, int w0, int w1, int w3, int w4) {
    glm::dvec3 e1, e2;
    orthonormalBasis(dir, e1, e2);
    const double offset = std::clamp(0.2 * stepLen, 0.1, 0.5);
    const glm::dvec3 halfStep = 0.5 * stepLen * dir;
    glm::dvec3 found[3];
    int failed = 0;
    for (int k = 0; k < 3; ++k) {
        const glm::dvec3 start = surfacePos + offset * probeDirection(e1, e2, k);
        int m = materialAt(start);
        if (clutter && isSpike5(w0, w1, m, w3, w4)) m = nnMaterial(start);
        const std::optional<glm::dvec3> q = findSurface(materialAt, start, m == cur ? -halfStep : halfStep, 5, 0.2);
        if (q) {
            found[k] = *q;
        } else {
            found[k] = surfacePos;
            ++failed;
        }
    }
    if (failed >= 2) return std::nullopt;
    const glm::dvec3 c = glm::cross(found[1] - found[2], found[0] - found[2]);
    const double l = glm::length(c);
    if (!(l > 1e-8)) return std::nullopt;
    glm::dvec3 n = c / l;
    if (glm::dot(n, dir) > 0.0) n = -n;
    return n;
}

int majorityOther(const std::array<int, 8>& corners, int current) {
    int other = -1, best = 0;
    for (int k = 0; k < 8; ++k) {
        if (corners[std::size_t(k)] == current) continue;
        int count = 0;
        for (int j = 0; j < 8; ++j) count += corners[std::size_t(j)] == corners[std::size_t(k)] ? 1 : 0;
        if (count > best || (count == best && corners[std::size_t(k)] < other)) {
            best = count;
            other = corners[std::size_t(k)];
        }
    }
    return other;
}

glm::dvec4 TwoStepCompositor::color(int from, int to) const {
    const Rgba& c = table->at(to, from);
    return {c.r, c.g, c.b, c.a};
}

void TwoStepCompositor::begin(int m) {
    acc = glm::dvec4(0.0);
    cur = m;
    interior = color(m, m);
}

void TwoStepCompositor::cross(int to, const glm::dvec4& c) {
    if (c.a > 0.0) {
        const double w = (1.0 - acc.a) * std::min(c.a, 1.0);
        acc += glm::dvec4(w * glm::dvec3(c), w);
    }
    cur = to;
    interior = color(to, to);
}

void TwoStepCompositor::interiorOver(double len) {
    if (!(len > 0.0) || !(interior.a > 0.0)) return;
    const double a = interior.a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - std::clamp(interior.a, 0.0, 1.0), len);
    const double w = (1.0 - acc.a) * a;
    acc += glm::dvec4(w * glm::dvec3(interior), w);
}

} // namespace material

using namespace material;

MaterialReference::MaterialReference(const Scene& scene) : scene_(scene), mode_(scene.settings.mode) {
    if (!scene.volume || !scene.embedding) throw InputError("<scene>", "volume/embedding", "loaded scene data");
    if (!isTwoStepMaterialMode(mode_))
        throw InputError("<scene>", "settings.mode", "a two-step material mode (" + renderModeList(ModeFamily::TwoStep) + ")",
                         std::string(renderModeName(mode_)));
    const Volume& v = *scene.volume;
    size_ = {v.width(), v.height(), v.depth()};
    const FloatBox box = shaderClipBox(scene);
    boxLo_ = box.lo;
    boxHi_ = box.hi;
    // The independent classification (render/oracle), never the tables the GPU path uploads.
    const oracle::TfOracle tf(scene.tf);
    const oracle::MaterialGrid ids(tf, kMaterialIdSize);
    ids_ = oracle::toImage(ids);
    transitions_ = oracle::transitionImage(tf);
    materials_ = oracle::voxelMaterials(v, *scene.embedding, ids);
    const bool voxelSurface = mode_ == RenderMode::MaterialMC || mode_ == RenderMode::MaterialSurfaceNets;
    if (voxelSurface && scene.settings.clutterRemoval) materials_ = oracle::withoutIsolatedVoxels(materials_, size_);
    // The surface net is the production extraction (core/derived/SurfaceNets), run on the oracle's
    // material IDs; its own unit tests check it against hand-computed vertices.
    if (mode_ == RenderMode::MaterialSurfaceNets)
        net_ = extractSurfaceNet(materials_, v.size(), scene.settings.surfaceNetsSmoothing);
    if (mode_ == RenderMode::MaterialEmbedded) embedding_ = oracle::voxelEmbedding(v, *scene.embedding);
}

TwoStepCompositor MaterialReference::compositor() const {
    TwoStepCompositor s;
    s.table = &transitions_;
    s.ertThreshold = double(float(scene_.settings.ertThreshold)); // the shader's float uniform
    s.shading = scene_.settings.shading;
    return s;
}

int MaterialReference::voxelMaterial(const glm::ivec3& v) const {
    const int x = std::clamp(v.x, 0, size_.x - 1), y = std::clamp(v.y, 0, size_.y - 1),
              z = std::clamp(v.z, 0, size_.z - 1);
    return materials_[std::size_t(x + std::int64_t(size_.x) * (y + std::int64_t(size_.y) * z))];
}

int MaterialReference::materialAt(const glm::dvec3& p) const {
    // GL_LINEAR with CLAMP_TO_EDGE on (u·o, v·o, o): texel centres at i + ½.
    const glm::dvec4 e = sampleLinear3D<4>(embedding_.data(), size_, p);
    if (e.z < 0.5) return 0;
    return ids_.at(oracle::nearestTexel(e.x / e.z, ids_.size), oracle::nearestTexel(e.y / e.z, ids_.size));
}

std::optional<glm::dvec3> MaterialReference::findSurface(glm::dvec3 low, const glm::dvec3& stepVec, int iterations,
                                                         double bias) const {
    return material::findSurface([this](const glm::dvec3& p) { return materialAt(p); }, low, stepVec, iterations,
                                 bias);
}

std::optional<glm::dvec3> MaterialReference::estimateNormal(const glm::dvec3& surfacePos, const glm::dvec3& dir,
                                                            double stepLen, int cur, int w0, int w1, int w3,
                                                            int w4) const {
    return material::estimateNormal([this](const glm::dvec3& p) { return materialAt(p); },
                                    [this](const glm::dvec3& p) { return nnMaterial(p); },
                                    scene_.settings.clutterRemoval, surfacePos, dir, stepLen, cur, w0, w1, w3, w4);
}

glm::dvec3 MaterialReference::entryNormal(const FloatRay& r) const {
    if (r.tEnter <= 0.f) return -glm::dvec3(r.dir);
    int axis = -1;
    float best = -3.0e38f;
    for (int i = 0; i < 3; ++i) {
        if (std::abs(r.dir[i]) < kParallelEpsF) continue;
        const float inv = 1.f / r.dir[i];
        const float t = std::min((boxLo_[i] - r.origin[i]) * inv, (boxHi_[i] - r.origin[i]) * inv);
        if (t > best) {
            best = t;
            axis = i;
        }
    }
    if (axis < 0) return -glm::dvec3(r.dir);
    glm::dvec3 n(0.0);
    n[axis] = r.dir[axis] > 0.f ? -1.0 : 1.0;
    return n;
}

glm::dvec4 MaterialReference::castNN(const FloatRay& r, const glm::dvec3& eye) const {
    const glm::vec3 p0 = r.origin + r.tEnter * r.dir;
    const float len = r.tExit - r.tEnter;
    const glm::dvec3 dir(r.dir), p0d(p0);
    const glm::dvec3 entryN = entryNormal(r);
    Dda d;
    d.init(p0, r.dir, len, 0.f);
    int m = voxelMaterial(d.cell);
    float t0 = 0.f, t1 = d.segmentEnd();
    glm::dvec3 n = entryN;
    bool last = t1 >= len;
    TwoStepCompositor s = compositor();
    s.begin(r.tEnter <= 0.f ? m : 0);
    const int guard = size_.x + size_.y + size_.z + 8;
    for (int it = 0; it < guard; ++it) {
        int mNext = m;
        float nt1 = t1;
        glm::dvec3 nn = n;
        if (!last) {
            d.advance();
            mNext = voxelMaterial(d.cell);
            nt1 = d.segmentEnd();
            nn = d.faceNormal(entryN);
        }
        const int mc = scene_.settings.clutterRemoval ? clutter3(s.cur, m, mNext) : m;
        if (mc != s.cur) {
            glm::dvec4 c = s.color(s.cur, mc);
            if (s.wantsShading(c))
                c = glm::dvec4(phongHeadlight(glm::dvec3(c), p0d + double(t0) * dir, n, eye, kPhongNN), c.a);
            s.cross(mc, c);
        }
        s.interiorOver(double(t1) - double(t0));
        if (last || s.done()) break;
        last = nt1 >= len;
        m = mNext;
        t0 = t1;
        t1 = nt1;
        n = nn;
    }
    return s.acc;
}

glm::dvec4 MaterialReference::castEmbedded(const FloatRay& r, const glm::dvec3& eye) const {
    const float step = float(scene_.settings.stepSize);
    const int n = r.samples;
    const glm::dvec3 dir(r.dir);
    auto samplePos = [&](int i) { return glm::dvec3(r.origin + (r.tEnter + float(i) * step) * r.dir); };
    int w2 = materialAt(samplePos(0));
    int w3 = materialAt(samplePos(std::min(1, n - 1)));
    int w4 = materialAt(samplePos(std::min(2, n - 1)));
    int w0 = r.tEnter <= 0.f ? w2 : 0;
    int w1 = w0;
    TwoStepCompositor s = compositor();
    s.begin(w1);
    const glm::dvec3 entryN = entryNormal(r);
    const bool clutter = scene_.settings.clutterRemoval;
    for (int c = 0; c < n; ++c) {
        const float t = r.tEnter + float(c) * step;
        const glm::dvec3 p(r.origin + t * r.dir);
        if (clutter && isSpike5(w0, w1, w2, w3, w4)) w2 = nnMaterial(p);
        if (w2 != s.cur) {
            glm::dvec4 col = s.color(s.cur, w2);
            if (s.wantsShading(col)) {
                if (c == 0) {
                    col = glm::dvec4(phongHeadlight(glm::dvec3(col), p, entryN, eye, kPhongSmooth), col.a);
                } else if (const auto surf = findSurface(samplePos(c - 1), double(step) * dir, 10, 0.5)) {
                    if (const auto nrm = estimateNormal(*surf, dir, step, w2, w0, w1, w3, w4))
                        col = glm::dvec4(phongHeadlight(glm::dvec3(col), *surf, *nrm, eye, kPhongSmooth), col.a);
                }
            }
            s.cross(w2, col);
        }
        s.interiorOver(std::min(double(step), double(r.tExit) - double(t)));
        if (s.done()) break;
        w0 = w1;
        w1 = w2;
        w2 = w3;
        w3 = w4;
        if (c + 3 < n) w4 = materialAt(samplePos(c + 3));
    }
    return s.acc;
}

glm::dvec4 MaterialReference::castMC(const FloatRay& r, const glm::dvec3& eye,
                                     std::vector<MaterialCrossing>* log) const {
    const glm::vec3 p0 = r.origin + r.tEnter * r.dir;
    const float len = r.tExit - r.tEnter;
    const glm::dvec3 dir(r.dir), p0d(p0);
    glm::dvec3 lastNormal = entryNormal(r);
    TwoStepCompositor s = compositor();
    auto crossInto = [&](int to, const glm::dvec3& pos, const glm::dvec3& n) {
        if (log) log->push_back({s.cur, to, pos, n});
        glm::dvec4 c = s.color(s.cur, to);
        if (s.wantsShading(c)) c = glm::dvec4(phongHeadlight(glm::dvec3(c), pos, n, eye, kPhongSmooth), c.a);
        s.cross(to, c);
    };
    Dda v;
    v.init(p0, r.dir, len, 0.f);
    const int mEntry = voxelMaterial(v.cell);
    s.begin(r.tEnter <= 0.f ? mEntry : 0);
    if (mEntry != s.cur) crossInto(mEntry, p0d, lastNormal);

    Dda d;
    d.init(p0, r.dir, len, 0.5f);
    double tLast = 0.0;
    const int guard = size_.x + size_.y + size_.z + 8;
    for (int it = 0; it < guard && !s.done(); ++it) {
        const float tStart = d.t;
        const float tEnd = d.segmentEnd();
        std::array<int, 8> mats{};
        int index = 0;
        for (int k = 0; k < 8; ++k) {
            mats[std::size_t(k)] = voxelMaterial(d.cell + oracle::mcCorner(k));
        }
        index = oracle::mcCase(mats, s.cur);
        if (index != 0) {
            const int other = majorityOther(mats, s.cur);
            if (index == 255) {
                s.interiorOver(double(tStart) - tLast);
                tLast = tStart;
                const glm::dvec3 fn = d.faceNormal(lastNormal);
                crossInto(other, glm::dvec3(p0 + tStart * r.dir), fn);
                lastNormal = fn;
            } else {
                const glm::dvec3 a(p0 + tStart * r.dir);
                const double segLen = double(tEnd - tStart);
                const glm::dvec3 origin = glm::dvec3(glm::vec3(d.cell) + 0.5f);
                auto mid = [&](int e) {
                    const std::array<int, 2> ec = oracle::mcEdge(e);
                    return origin + 0.5 * glm::dvec3(oracle::mcCorner(ec[0]) + oracle::mcCorner(ec[1]));
                };
                struct McHit {
                    double t;
                    glm::dvec3 n;
                };
                oracle_hits::SortedHits<McHit, 3> hits;
                const auto& row = mc::kTriTable[std::size_t(index)];
                for (int k = 0; k < 15; k += 3) {
                    if (row[std::size_t(k)] < 0) break;
                    const glm::dvec3 q0 = mid(row[std::size_t(k)]), q1 = mid(row[std::size_t(k + 1)]),
                                     q2 = mid(row[std::size_t(k + 2)]);
                    // Möller–Trumbore with material_mc.frag triangleHit's tolerances.
                    glm::dvec3 bary(0.0);
                    const double t = oracle_hits::triangleHit(a, dir, q0, q1, q2, {1e-4, 1e-6}, bary);
                    if (!(t > 1e-5 && t <= segLen) || hits.nearKept(t, 1e-5)) continue;
                    glm::dvec3 nrm = glm::cross(q1 - q0, q2 - q0);
                    const double nl = glm::length(nrm);
                    nrm = nl > 1e-12 ? nrm / nl : lastNormal;
                    if (glm::dot(nrm, dir) > 0.0) nrm = -nrm;
                    hits.insert({t, nrm}, 1e-5);
                }
                const int here = s.cur;
                for (int h = 0; h < hits.count; ++h) {
                    const double th = double(tStart) + hits.hit[h].t;
                    s.interiorOver(th - tLast);
                    tLast = th;
                    crossInto(h % 2 == 0 ? other : here, p0d + th * dir, hits.hit[h].n);
                    lastNormal = hits.hit[h].n;
                    if (s.done()) break;
                }
            }
        }
        if (s.done()) break;
        s.interiorOver(double(tEnd) - tLast);
        tLast = tEnd;
        if (tEnd >= len) break;
        d.advance();
    }
    return s.acc;
}

glm::dvec4 MaterialReference::accumulate(const Camera& camera, int px, int py, int width, int height) const {
    const RenderSettings& st = scene_.settings;
    const FloatRay r = shaderRay(camera, glm::dvec3(boxLo_), glm::dvec3(boxHi_), float(st.stepSize), px, py, width,
                                 height);
    glm::dvec4 acc(0.0);
    if (r.samples > 0) {
        const glm::dvec3 eye(glm::vec3(camera.eye));
        switch (mode_) {
        case RenderMode::MaterialNN: acc = castNN(r, eye); break;
        case RenderMode::MaterialEmbedded: acc = castEmbedded(r, eye); break;
        case RenderMode::MaterialMC: acc = castMC(r, eye); break;
        case RenderMode::MaterialSurfaceNets: acc = castSN(r, eye); break;
        default: break;
        }
    }
    return acc;
}

std::vector<MaterialCrossing> MaterialReference::crossings(const Camera& camera, int px, int py, int width,
                                                           int height) const {
    if (mode_ != RenderMode::MaterialMC && mode_ != RenderMode::MaterialSurfaceNets)
        throw InputError("<scene>", "settings.mode", "material-mc or material-surfacenets (surface crossings)",
                         std::string(renderModeName(mode_)));
    const RenderSettings& st = scene_.settings;
    const FloatRay r = shaderRay(camera, glm::dvec3(boxLo_), glm::dvec3(boxHi_), float(st.stepSize), px, py, width,
                                 height);
    std::vector<MaterialCrossing> out;
    if (r.samples > 0) {
        const glm::dvec3 eye(glm::vec3(camera.eye));
        if (mode_ == RenderMode::MaterialMC) castMC(r, eye, &out);
        else castSN(r, eye, &out);
    }
    return out;
}

} // namespace mvr
