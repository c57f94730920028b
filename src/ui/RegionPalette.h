#pragma once
// Colours for new TF regions that stay apart from the ones already there: candidates of many hues
// and three lightnesses, the one whose smallest CIELAB distance (ΔE*ab, CIE 1976, of the opaque
// sRGB colours) to every existing region colour is largest.
#include "core/Color.h"

#include <cstdint>
#include <vector>

namespace mvr::ui {

// CIE 1976 ΔE*ab between the opaque sRGB colours (alpha ignored), D65 white.
double deltaE(const Rgba& a, const Rgba& b);

// The candidate farthest (max–min ΔE) from `existing`, with alpha `alpha`; ties and an empty
// list are decided by `seed` (so successive calls without regions still vary).
Rgba distinctRegionColor(const std::vector<Rgba>& existing, std::uint32_t seed, float alpha = 50.f / 255.f);

// The number of candidates distinctRegionColor chooses from.
int regionColorCandidates();

} // namespace mvr::ui
