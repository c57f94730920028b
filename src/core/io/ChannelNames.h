#pragma once
// Channel (dimension) names stored inside a volume file, as mvr's Python tools write them
// (datasets-scripts volume.py): the JSON {"mvr_datasets": 1, "channels": [...]} in a NIfTI
// comment extension (mvr's NIfTI writer adds one too), or in the NRRD key/value pair
// `mvr_datasets:=` that mvr's NRRD writer adds.
#include "core/Volume.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mvr::io {

inline constexpr const char* kChannelNamesKey = "mvr_datasets";

// The names in `text`, or empty when it is not that JSON (another tool's comment) or its count
// is not `dims`. Never throws.
std::vector<std::string> parseChannelNames(std::string_view text, std::int64_t dims);
// The JSON for the volume's names; empty when it has none of its own (the defaults dim0, dim1, …).
std::string channelNamesJson(const Volume& v);

} // namespace mvr::io
