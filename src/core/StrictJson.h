#pragma once
// Strict reading of JSON objects: every key is consumed explicitly, and whatever is left at
// finish() is an "unknown key" error. All errors name the file and the full key path.
#include "core/Color.h"
#include "core/Error.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

#include <set>
#include <string>

namespace mvr {

class StrictObject {
public:
    StrictObject(const nlohmann::json& j, std::string path, std::string file);

    bool has(const std::string& key) const { return j_.contains(key); }
    const std::string& path() const { return path_; }
    const std::string& file() const { return file_; }
    std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

    // Marks `key` as consumed and returns its value; throws if missing.
    const nlohmann::json& at(const std::string& key);
    StrictObject object(const std::string& key) { return StrictObject(at(key), keyPath(key), file_); }

    double number(const std::string& key, double lo, double hi);
    double number(const std::string& key, double lo, double hi, double fallback);
    int integer(const std::string& key, int lo, int hi);
    int integer(const std::string& key, int lo, int hi, int fallback);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key);
    std::string string(const std::string& key, const std::string& fallback);
    glm::dvec2 vec2(const std::string& key, double lo, double hi);
    glm::dvec3 vec3(const std::string& key, double lo, double hi);
    glm::dvec3 vec3(const std::string& key, double lo, double hi, const glm::dvec3& fallback);
    glm::dvec4 vec4(const std::string& key, double lo, double hi, const glm::dvec4& fallback);

    // Throws for any key that was not consumed.
    void finish() const;

    // Helpers for values that are not object members (array elements).
    static double numberValue(const nlohmann::json& v, const std::string& path, const std::string& file, double lo,
                              double hi);
    static Rgba rgbaValue(const nlohmann::json& v, const std::string& path, const std::string& file);
    static glm::dvec2 vec2Value(const nlohmann::json& v, const std::string& path, const std::string& file, double lo,
                                double hi);
    [[noreturn]] void fail(const std::string& key, const std::string& expected, const std::string& found = {}) const;

private:
    const nlohmann::json& j_;
    std::string path_, file_;
    std::set<std::string> used_;
};

std::string jsonTypeName(const nlohmann::json& v);

} // namespace mvr
