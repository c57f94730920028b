#pragma once
// NRRD volumes through Teem (.nrrd, .nhdr).
#include "core/Volume.h"

#include <filesystem>

namespace mvr::io {

Volume readNrrdVolume(const std::filesystem::path& p);
// float32, raw encoding, attached data; components on axis 0 (kind "vector") when D > 1;
// spacing and origin as space directions / space origin of a 3-D space.
void writeNrrdVolume(const Volume& v, const std::filesystem::path& p);

} // namespace mvr::io
