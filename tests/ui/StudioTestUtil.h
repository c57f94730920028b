#pragma once
// Helpers of the GL tests (mvr_studio_gui_tests, under xvfb-run): a headless render of a scene to
// compare the view with, image comparison, the folder for the images of the last run.
// glad (through the render headers) must come before Qt's GL headers.
#include "render/HeadlessContext.h"
#include "render/Renderer.h"

#include "core/io/Png.h"

#include <QDir>
#include <QImage>
#include <QString>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace mvr::uitest {

// The renderer on a headless context, in a thread of its own: a thread has one current context,
// and the Qt (GLX) context stays current on the GUI thread.
inline io::Image8 headlessRender(const Scene& scene, const Camera& camera, int w, int h, std::string& error) {
    io::Image8 out;
    std::thread t([&] {
        try {
            auto ctx = HeadlessContext::create();
            Renderer r(ctx->limits());
            r.render(scene, camera, w, h);
            out = r.readImage();
        } catch (const std::exception& e) {
            error = e.what();
        }
    });
    t.join();
    return out;
}

struct Diff {
    std::int64_t pixels = 0, over = 0;
    int maxDiff = 0;
};

// Pixels whose largest RGB difference exceeds `tol` (alpha is 1 in both by construction).
inline Diff compare(const QImage& a, const QImage& b, int tol) {
    Diff d;
    const QImage x = a.convertToFormat(QImage::Format_RGBA8888), y = b.convertToFormat(QImage::Format_RGBA8888);
    for (int r = 0; r < x.height(); ++r) {
        const uchar* p = x.constScanLine(r);
        const uchar* q = y.constScanLine(r);
        for (int c = 0; c < x.width(); ++c) {
            int m = 0;
            for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(int(p[4 * c + k]) - int(q[4 * c + k])));
            d.maxDiff = std::max(d.maxDiff, m);
            if (m > tol) ++d.over;
            ++d.pixels;
        }
    }
    return d;
}

inline QImage toQImage(const io::Image8& img) {
    QImage q(img.width, img.height, QImage::Format_RGBA8888);
    for (int y = 0; y < img.height; ++y)
        std::memcpy(q.scanLine(y), img.rgba.data() + std::size_t(y) * std::size_t(img.width) * 4, std::size_t(img.width) * 4);
    return q;
}

inline QString outDir() {
    const QString d = QStringLiteral(MVR_UI_TEST_OUT);
    QDir().mkpath(d);
    return d;
}

} // namespace mvr::uitest
