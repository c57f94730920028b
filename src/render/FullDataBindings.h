#pragma once
// The buffer and image bindings of the full-data compute shaders, by name: each value is the
// `layout(binding = N)` of the block or image in the shader named beside it (texture units are
// assigned by TextureBinder, ModePass.h, and need no table).
#include "render/gl/GlLoader.h"

namespace mvr::fullbind {

// modes/full_composite.comp
inline constexpr GLuint kRays = 0;      // buffer Rays
inline constexpr GLuint kPositions = 1; // buffer Positions
inline constexpr GLuint kOpen = 2;      // buffer Open
inline constexpr GLuint kTarget = 0;    // image2D uTarget (also in full_preview_fill.comp)
// modes/full_preview_fill.comp
inline constexpr GLuint kPending = 0; // buffer Pending
// modes/full_collect.comp
inline constexpr GLuint kSegments = 0; // buffer Segments
inline constexpr GLuint kOutput = 1;   // buffer Output

} // namespace mvr::fullbind
