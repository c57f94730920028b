// Mode `material-embedded` with shading (see material_embedded.frag): the same shader with the
// surface refinement and normal estimate compiled in.
#define MVR_MATERIAL_SHADING 1
#include "modes/material_embedded.frag"
