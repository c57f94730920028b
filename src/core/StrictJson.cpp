#include "core/StrictJson.h"

#include <cmath>

namespace mvr {

using nlohmann::json;

std::string jsonTypeName(const json& v) {
    if (v.is_number()) return "number " + v.dump();
    if (v.is_string()) return "string " + v.dump();
    return std::string(v.type_name());
}

StrictObject::StrictObject(const json& j, std::string path, std::string file)
    : j_(j), path_(std::move(path)), file_(std::move(file)) {
    if (!j_.is_object()) throw InputError(file_, path_.empty() ? "<root>" : path_, "an object", jsonTypeName(j_));
}

void StrictObject::fail(const std::string& key, const std::string& expected, const std::string& found) const {
    throw InputError(file_, keyPath(key), expected, found);
}

const json& StrictObject::at(const std::string& key) {
    auto it = j_.find(key);
    if (it == j_.end()) fail(key, "a value (required key is missing)");
    used_.insert(key);
    return *it;
}

double StrictObject::numberValue(const json& v, const std::string& path, const std::string& file, double lo,
                                 double hi) {
    if (!v.is_number()) throw InputError(file, path, "a number", jsonTypeName(v));
    const double d = v.get<double>();
    if (!(std::isfinite(d) && d >= lo && d <= hi))
        throw InputError(file, path, "a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", v.dump());
    return d;
}

double StrictObject::number(const std::string& key, double lo, double hi) {
    return numberValue(at(key), keyPath(key), file_, lo, hi);
}
double StrictObject::number(const std::string& key, double lo, double hi, double fallback) {
    return has(key) ? number(key, lo, hi) : fallback;
}

int StrictObject::integer(const std::string& key, int lo, int hi) {
    const json& v = at(key);
    if (!v.is_number_integer()) fail(key, "an integer", jsonTypeName(v));
    const auto i = v.get<long long>();
    if (i < lo || i > hi) fail(key, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", v.dump());
    return int(i);
}
int StrictObject::integer(const std::string& key, int lo, int hi, int fallback) {
    return has(key) ? integer(key, lo, hi) : fallback;
}

bool StrictObject::boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const json& v = at(key);
    if (!v.is_boolean()) fail(key, "true or false", jsonTypeName(v));
    return v.get<bool>();
}

std::string StrictObject::string(const std::string& key) {
    const json& v = at(key);
    if (!v.is_string()) fail(key, "a string", jsonTypeName(v));
    return v.get<std::string>();
}
std::string StrictObject::string(const std::string& key, const std::string& fallback) {
    return has(key) ? string(key) : fallback;
}

namespace {
template <int N>
void numberArray(const json& v, const std::string& path, const std::string& file, double lo, double hi, double* out) {
    if (!v.is_array() || v.size() != std::size_t(N))
        throw InputError(file, path, "an array of " + std::to_string(N) + " numbers", jsonTypeName(v));
    for (int i = 0; i < N; ++i)
        out[i] = StrictObject::numberValue(v[std::size_t(i)], path + "[" + std::to_string(i) + "]", file, lo, hi);
}
} // namespace

glm::dvec2 StrictObject::vec2Value(const json& v, const std::string& path, const std::string& file, double lo,
                                   double hi) {
    double a[2];
    numberArray<2>(v, path, file, lo, hi, a);
    return {a[0], a[1]};
}

glm::dvec2 StrictObject::vec2(const std::string& key, double lo, double hi) {
    return vec2Value(at(key), keyPath(key), file_, lo, hi);
}

glm::dvec3 StrictObject::vec3(const std::string& key, double lo, double hi) {
    double a[3];
    numberArray<3>(at(key), keyPath(key), file_, lo, hi, a);
    return {a[0], a[1], a[2]};
}
glm::dvec3 StrictObject::vec3(const std::string& key, double lo, double hi, const glm::dvec3& fallback) {
    return has(key) ? vec3(key, lo, hi) : fallback;
}
glm::dvec4 StrictObject::vec4(const std::string& key, double lo, double hi, const glm::dvec4& fallback) {
    if (!has(key)) return fallback;
    double a[4];
    numberArray<4>(at(key), keyPath(key), file_, lo, hi, a);
    return {a[0], a[1], a[2], a[3]};
}

Rgba StrictObject::rgbaValue(const json& v, const std::string& path, const std::string& file) {
    double a[4];
    numberArray<4>(v, path, file, 0.0, 1.0, a);
    return {float(a[0]), float(a[1]), float(a[2]), float(a[3])};
}

void StrictObject::finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
        if (!used_.count(it.key())) throw InputError(file_, keyPath(it.key()), "a known key (unknown key)");
}

} // namespace mvr
