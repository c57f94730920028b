// Straight colour from a premultiplied RGBA texel, filtered or not (the colour TF and the colour
// volume are stored premultiplied so that linear filtering does not darken edges, docs/decisions.md D16).
vec4 unpremultiply(vec4 c) {
    return c.a > 0.0 ? vec4(c.rgb / c.a, c.a) : vec4(0.0);
}
