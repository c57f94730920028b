// Renders the phantom headless with an installed mvr and checks that the volume shows: the
// centre pixel must differ from the background. Exit code 0 only then.
#include "core/Phantom.h"
#include "render/HeadlessContext.h"
#include "render/Renderer.h"

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <exception>

int main() {
    try {
        mvr::PhantomParams params;
        params.size = 16;
        params.dims = 4;
        const mvr::Scene scene = mvr::makePhantomScene(mvr::makePhantom(params));
        auto context = mvr::HeadlessContext::create();
        std::printf("context: %s\n", context->description().c_str());
        mvr::Renderer renderer(context->limits());
        const int size = 32;
        renderer.render(scene, scene.effectiveCamera(), size, size);
        const mvr::io::Image8 image = renderer.readImage();
        if (image.width != size || image.height != size) {
            std::fprintf(stderr, "image is %dx%d, expected %dx%d\n", image.width, image.height, size, size);
            return 1;
        }
        const auto& bg = scene.settings.background;
        const int background[4] = {int(bg.r * 255.0 + 0.5), int(bg.g * 255.0 + 0.5), int(bg.b * 255.0 + 0.5),
                                   int(bg.a * 255.0 + 0.5)};
        const std::size_t centre = (std::size_t(size / 2) * size + size / 2) * 4;
        int diff = 0;
        for (int c = 0; c < 4; ++c) diff = std::max(diff, std::abs(int(image.rgba[centre + c]) - background[c]));
        std::printf("centre pixel %d %d %d %d, background %d %d %d %d\n", image.rgba[centre], image.rgba[centre + 1],
                    image.rgba[centre + 2], image.rgba[centre + 3], background[0], background[1], background[2],
                    background[3]);
        if (diff <= 2) {
            std::fprintf(stderr, "the centre pixel is the background: nothing was rendered\n");
            return 1;
        }
        std::printf("mvr consumer: ok\n");
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mvr consumer: %s\n", e.what());
        return 1;
    }
}
