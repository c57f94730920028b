// NIfTI-1 and NIfTI-2, plain and gzip (the name follows the input: gzip magic → .nii.gz).
#include "FuzzCommon.h"
#include "core/io/NiftiFormat.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
    const auto p = mvr::fuzz::writeFile(gz ? "in.nii.gz" : "in.nii", data, size);
    mvr::fuzz::expectInputErrorOnly([&] { mvr::fuzz::checkVolume(mvr::io::readNiftiVolume(p)); });
    return 0;
}
