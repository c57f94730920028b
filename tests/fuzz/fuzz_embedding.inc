// Included by fuzz_npy/csv/f32.cpp with MVR_FUZZ_EXT: an embedding file; a read one must hold finite points.
#include "FuzzCommon.h"
#include "core/io/EmbeddingIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto p = mvr::fuzz::writeFile("in" MVR_FUZZ_EXT, data, size);
    mvr::fuzz::expectInputErrorOnly([&] {
        const mvr::Embedding e = mvr::io::readEmbedding(p);
        for (std::int64_t i = 0; i < e.size(); ++i) {
            const glm::dvec2 q = e.normalized(i);
            if (!std::isfinite(q.x) || !std::isfinite(q.y)) std::abort();
        }
    });
    return 0;
}
