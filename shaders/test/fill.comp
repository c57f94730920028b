// Unit-test shader: values[i] = fillValue(i) + FILL_OFFSET for i < count.
#include "include_me.glsl"

#ifndef FILL_OFFSET
#define FILL_OFFSET 0u
#endif

layout(local_size_x = 64) in;

layout(std430, binding = 0) writeonly buffer Values {
    uint values[];
};

uniform uint count;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < count) values[i] = fillValue(i) + FILL_OFFSET;
}
