// A detached NRRD header and its data file: the input is "<header>\n----\n<data>", the header
// going to in.nhdr and the data to `data` next to it (the seeds say "data file: data").
#include "FuzzCommon.h"
#include "core/io/NrrdFormat.h"

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto [header, body] = mvr::fuzz::splitAt(std::string_view(reinterpret_cast<const char*>(data), size), "\n----\n");
    mvr::fuzz::writeFile("data", body);
    const auto p = mvr::fuzz::writeFile("in.nhdr", header);
    mvr::fuzz::expectInputErrorOnly([&] { mvr::fuzz::checkVolume(mvr::io::readNrrdVolume(p)); });
    return 0;
}
