// The preview of an unfinished full-data run (render/PreviewFill.h is the CPU path and the
// oracle): a pixel whose ray has nothing resolved yet takes the colour of the corner of its
// smallest 2-, 4- or 8-pixel block whose ray has. Pending pixels are only written and their
// corners only read, so one dispatch may read and write the same image.
layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer Pending { uint pending[]; }; // per pixel, row 0 = top

layout(rgba32f, binding = 0) uniform image2D uTarget;
uniform ivec2 uImageSize;

bool isPending(int x, int y) { return pending[y * uImageSize.x + x] != 0u; }

void main() {
    int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
    if (x >= uImageSize.x || y >= uImageSize.y || !isPending(x, y)) return;
    for (int s = 2; s <= 8; s *= 2) {
        int ax = x & ~(s - 1), ay = y & ~(s - 1);
        if ((ax == x && ay == y) || isPending(ax, ay)) continue;
        vec4 c = imageLoad(uTarget, ivec2(ax, uImageSize.y - 1 - ay));
        imageStore(uTarget, ivec2(x, uImageSize.y - 1 - y), c);
        return;
    }
}
