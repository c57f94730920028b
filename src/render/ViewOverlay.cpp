#include "render/ViewOverlay.h"

#include "core/RayGeometry.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>

namespace mvr {

namespace {

// The camera's frame as Camera::pixelRay builds it.
struct Frame {
    glm::dvec3 eye, f, s, u;
    double tanHalf, aspect, nearPlane;
};

Frame frameOf(const Camera& c, int width, int height) {
    Frame fr;
    fr.eye = c.eye;
    fr.f = glm::normalize(c.target - c.eye);
    fr.s = glm::normalize(glm::cross(fr.f, c.up));
    fr.u = glm::cross(fr.s, fr.f);
    fr.tanHalf = std::tan(glm::radians(c.fovYDeg) * 0.5);
    fr.aspect = double(std::max(width, 1)) / double(std::max(height, 1));
    fr.nearPlane = c.nearPlane;
    return fr;
}

// Camera coordinates (along s, along u, depth along f) to pixels.
glm::dvec2 toPixel(const Frame& fr, const glm::dvec3& cam, int width, int height) {
    const double ndcX = cam.x / (cam.z * fr.tanHalf * fr.aspect), ndcY = cam.y / (cam.z * fr.tanHalf);
    return {(ndcX + 1.0) * 0.5 * width, (1.0 - ndcY) * 0.5 * height};
}

glm::dvec3 toCamera(const Frame& fr, const glm::dvec3& p) {
    const glm::dvec3 d = p - fr.eye;
    return {glm::dot(d, fr.s), glm::dot(d, fr.u), glm::dot(d, fr.f)};
}

// The segment p–q cut at the near plane, projected; nothing when it lies wholly in front of it.
std::optional<OverlaySegment> projectSegment(const Frame& fr, const glm::dvec3& p, const glm::dvec3& q, int width,
                                             int height, OverlayRgb color) {
    glm::dvec3 a = toCamera(fr, p), b = toCamera(fr, q);
    const double zn = fr.nearPlane;
    if (a.z < zn && b.z < zn) return std::nullopt;
    if (a.z < zn) a = a + (b - a) * ((zn - a.z) / (b.z - a.z));
    if (b.z < zn) b = b + (a - b) * ((zn - b.z) / (a.z - b.z));
    return OverlaySegment{toPixel(fr, a, width, height), toPixel(fr, b, width, height), color};
}

} // namespace

std::optional<glm::dvec2> projectToPixel(const Camera& c, const glm::dvec3& p, int width, int height) {
    const Frame fr = frameOf(c, width, height);
    const glm::dvec3 cam = toCamera(fr, p);
    if (!(cam.z > 0.0)) return std::nullopt;
    return toPixel(fr, cam, width, height);
}

std::vector<OverlaySegment> boxSegments(const Camera& c, const glm::dvec3& lo, const glm::dvec3& hi, int width,
                                        int height, OverlayRgb color) {
    const Frame fr = frameOf(c, width, height);
    std::vector<OverlaySegment> out;
    auto corner = [&](int i) { return glm::dvec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z); };
    for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
            if (!(i & bit))
                if (auto s = projectSegment(fr, corner(i), corner(i | bit), width, height, color)) out.push_back(*s);
    return out;
}

glm::dvec2 triadOrigin(int width, int height) {
    (void)width;
    return {kTriadMargin + kTriadLength, double(height) - kTriadMargin - kTriadLength};
}

std::vector<OverlaySegment> axesSegments(const Camera& c, int width, int height) {
    const Frame fr = frameOf(c, width, height);
    const glm::dvec2 o = triadOrigin(width, height);
    int order[3] = {0, 1, 2};
    // The axis pointing farthest into the screen first, so the nearer ones are drawn over it.
    std::sort(std::begin(order), std::end(order), [&](int a, int b) { return fr.f[a] > fr.f[b]; });
    std::vector<OverlaySegment> out;
    for (int a : order) {
        glm::dvec3 e(0.0);
        e[a] = 1.0;
        const glm::dvec2 d(glm::dot(e, fr.s), -glm::dot(e, fr.u)); // screen y grows downwards
        out.push_back({o, o + d * kTriadLength, kAxisColors[a]});
    }
    return out;
}

std::vector<OverlaySegment> clipFaceSegments(const Camera& c, VolumeSize size, const RenderSettings& s,
                                             ClipFace face, int width, int height) {
    const ClipBox box = clipBoxVoxels(glm::dvec3(size.x, size.y, size.z), s.clipMin, s.clipMax);
    const int a = face.axis, b = (a + 1) % 3, d = (a + 2) % 3;
    const Frame fr = frameOf(c, width, height);
    glm::dvec3 q[4];
    for (int i = 0; i < 4; ++i) {
        q[i][a] = face.max ? box.hi[a] : box.lo[a];
        q[i][b] = (i == 1 || i == 2) ? box.hi[b] : box.lo[b];
        q[i][d] = (i >= 2) ? box.hi[d] : box.lo[d];
    }
    std::vector<OverlaySegment> out;
    for (int i = 0; i < 4; ++i)
        if (auto seg = projectSegment(fr, q[i], q[(i + 1) % 4], width, height, kClipOutlineColor)) out.push_back(*seg);
    return out;
}

std::vector<ClipFace> changedClipFaces(const RenderSettings& before, const RenderSettings& after) {
    std::vector<ClipFace> out;
    for (int a = 0; a < 3; ++a) {
        if (before.clipMin[a] != after.clipMin[a]) out.push_back({a, false});
        if (before.clipMax[a] != after.clipMax[a]) out.push_back({a, true});
    }
    return out;
}

std::vector<OverlaySegment> viewOverlaySegments(const Camera& c, VolumeSize size, const RenderSettings& s,
                                                const std::vector<ClipFace>& clipFaces, int width, int height) {
    std::vector<OverlaySegment> out;
    if (s.showBbox) out = boxSegments(c, glm::dvec3(0.0), glm::dvec3(size.x, size.y, size.z), width, height);
    for (const ClipFace& f : clipFaces) {
        std::vector<OverlaySegment> q = clipFaceSegments(c, size, s, f, width, height);
        out.insert(out.end(), q.begin(), q.end());
    }
    if (s.showAxes) {
        std::vector<OverlaySegment> q = axesSegments(c, width, height);
        out.insert(out.end(), q.begin(), q.end());
    }
    return out;
}

void drawSegments(io::Image8& img, const std::vector<OverlaySegment>& segments) {
    const double hw = kOverlayLineWidth * 0.5;
    for (const OverlaySegment& s : segments) {
        if (!std::isfinite(s.a.x) || !std::isfinite(s.a.y) || !std::isfinite(s.b.x) || !std::isfinite(s.b.y)) continue;
        const int x0 = std::max(0, int(std::floor(std::min(s.a.x, s.b.x) - hw)));
        const int x1 = std::min(img.width - 1, int(std::ceil(std::max(s.a.x, s.b.x) + hw)));
        const int y0 = std::max(0, int(std::floor(std::min(s.a.y, s.b.y) - hw)));
        const int y1 = std::min(img.height - 1, int(std::ceil(std::max(s.a.y, s.b.y) + hw)));
        const glm::dvec2 ab = s.b - s.a;
        const double len2 = glm::dot(ab, ab);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 p(x + 0.5, y + 0.5);
                const double t = len2 > 0.0 ? std::clamp(glm::dot(p - s.a, ab) / len2, 0.0, 1.0) : 0.0;
                const glm::dvec2 q = s.a + ab * t;
                if (glm::dot(p - q, p - q) > hw * hw) continue;
                std::uint8_t* px = img.rgba.data() + (std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * 4;
                px[0] = s.color[0];
                px[1] = s.color[1];
                px[2] = s.color[2];
                px[3] = 255;
            }
    }
}

} // namespace mvr
