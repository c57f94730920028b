// Phong shading with a headlight (docs/decisions.md K4): the light sits at the camera (uEye), so the view
// and light vectors coincide. k = (ambient, diffuse, specular exponent); the specular term is white
// with weight 1. n must be a unit normal facing the viewer. The shaded colour is clamped to [0,1]
// (the reference let values > 1 accumulate, docs/decisions.md D19). Needs common/ray_setup.glsl (uEye).
const vec3 kPhongNN = vec3(0.1, 0.9, 128.0);     // material-nn
const vec3 kPhongSmooth = vec3(0.1, 1.0, 64.0);  // material-embedded, material-mc (and material-full)

vec3 phongHeadlight(vec3 c, vec3 pos, vec3 n, vec3 k) {
    vec3 toEye = uEye - pos;
    float d = length(toEye);
    vec3 l = d > 1e-6 ? toEye / d : n;
    float nl = max(dot(n, l), 0.0);
    vec3 refl = reflect(-l, n);
    float s = pow(max(dot(l, refl), 0.0), k.z);
    return clamp(k.x * c + k.y * nl * c + vec3(s), 0.0, 1.0);
}
