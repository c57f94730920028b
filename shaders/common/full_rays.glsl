// Shared by the full-data compute passes: the planned rays of one batch (pipeline::RayPlan,
// uploaded by render/FullDataRenderer) and the linear invocation index of a dispatch that may be
// split over x and y to stay within GL_MAX_COMPUTE_WORK_GROUP_COUNT.
struct FullRay {
    vec4 entrySpan; // xyz: entry point origin + tEnter·dir (voxel units); w: tExit − tEnter
    vec4 dir;       // xyz: unit direction, w: tEnter (0 when the ray starts inside the box)
    ivec4 info;     // x: pixel (y·width + x, row 0 = top), y: planned samples, z: resolved samples,
                    // w: offset of sample 0 in this batch's position buffer
};

// Every full-data pass declares layout(local_size_x = 64) (the C++ side sizes dispatches with it).
const uint kFullGroupSize = 64u;

uint linearInvocation() {
    return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * (gl_NumWorkGroups.x * kFullGroupSize);
}

// Image texel of a pixel: rows of the image count from the top, GL rows from the bottom.
ivec2 pixelTexel(int pixel, ivec2 size) {
    int y = pixel / size.x;
    return ivec2(pixel - y * size.x, size.y - 1 - y);
}
