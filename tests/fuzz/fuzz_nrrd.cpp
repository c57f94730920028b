// NRRD with attached data, every encoding Teem reads (raw, gzip, bzip2, ascii/text, hex).
#include "FuzzCommon.h"
#include "core/io/NrrdFormat.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto p = mvr::fuzz::writeFile("in.nrrd", data, size);
    mvr::fuzz::expectInputErrorOnly([&] { mvr::fuzz::checkVolume(mvr::io::readNrrdVolume(p)); });
    return 0;
}
