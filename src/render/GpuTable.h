#pragma once
// Base of the renderer's derived GPU tables (VTK style: one small class per table, each knowing
// when it needs an update). A table remembers the key of the inputs it was built from and
// rebuilds only when the key changed; `builds()` counts rebuilds so tests can assert that an
// edit re-uploads exactly what it should.
#include "render/gl/Texture.h"

#include <array>
#include <optional>
#include <cstdint>
#include <string>

namespace mvr {

using InputKey = std::array<std::uint64_t, 4>;

class GpuTable {
public:
    explicit GpuTable(std::string name) : name_(std::move(name)) {}
    const std::string& name() const { return name_; }
    int builds() const { return builds_; }
    const gl::Texture& texture() const { return texture_; }
    bool valid() const { return bool(texture_); }
    // Drops the GPU texture(s) and the input key: the next update builds again.
    virtual ~GpuTable() = default;
    GpuTable(GpuTable&&) = default;
    GpuTable& operator=(GpuTable&&) = default;
    virtual void release() {
        texture_ = gl::Texture();
        key_.reset();
    }

protected:
    // True when the table must be rebuilt for `key` (and records the key). The old texture goes
    // first: a build that throws (out of memory, a volume too large for GL) leaves no texture, so
    // the next frame builds again instead of sampling the previous inputs' table under the new key.
    bool needsBuild(const InputKey& key) {
        if (key_ && *key_ == key && texture_) return false;
        texture_ = gl::Texture();
        key_ = key;
        ++builds_;
        return true;
    }
    gl::Texture texture_;

private:
    std::string name_;
    std::optional<InputKey> key_;
    int builds_ = 0;
};

} // namespace mvr
