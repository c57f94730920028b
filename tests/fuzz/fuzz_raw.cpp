// Raw data and its JSON sidecar: the input is "<sidecar JSON>\0<raw bytes>" (JSON has no NUL).
#include "FuzzCommon.h"
#include "core/io/RawFormat.h"

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto [sidecar, raw] =
        mvr::fuzz::splitAt(std::string_view(reinterpret_cast<const char*>(data), size), std::string_view("\0", 1));
    const auto p = mvr::fuzz::writeFile("in.raw", raw);
    mvr::fuzz::writeFile("in.raw.json", sidecar);
    mvr::fuzz::expectInputErrorOnly([&] { mvr::fuzz::checkVolume(mvr::io::readRawVolume(p)); });
    return 0;
}
