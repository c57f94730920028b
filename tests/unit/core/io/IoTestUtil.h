#pragma once
// Shared helpers for the file-format tests: a per-test temporary folder, byte writers and an
// InputError matcher that checks the message names the file and the field.
#include "core/Error.h"
#include "core/Volume.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

namespace mvr::io::test {

namespace fs = std::filesystem;

class IoTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("mvr_io_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    fs::path path(const std::string& name) const { return dir_ / name; }
    // Names of every entry in the folder (to check that failed writes leave nothing behind).
    std::vector<std::string> entries() const {
        std::vector<std::string> out;
        for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
        std::sort(out.begin(), out.end());
        return out;
    }
    fs::path dir_;
};

inline void writeFile(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    ASSERT_TRUE(out.good()) << p;
}

inline std::string readFile(const fs::path& p) {
    std::string s(std::size_t(fs::file_size(p)), '\0');
    std::ifstream in(p, std::ios::binary);
    in.read(s.data(), std::streamsize(s.size()));
    return s;
}

template <class T> std::string bytesOf(const std::vector<T>& v, bool bigEndian = false) {
    std::string s(v.size() * sizeof(T), '\0');
    std::memcpy(s.data(), v.data(), s.size());
    if (bigEndian)
        for (std::size_t i = 0; i < v.size(); ++i) std::reverse(s.begin() + std::ptrdiff_t(i * sizeof(T)), s.begin() + std::ptrdiff_t((i + 1) * sizeof(T)));
    return s;
}

template <class T> void put(std::string& s, std::size_t offset, T v, bool bigEndian = false) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (bigEndian) std::reverse(b, b + sizeof(T));
    std::memcpy(s.data() + offset, b, sizeof(T));
}

// Runs f, expects an InputError whose what() names `file` (its file name suffices) and whose
// field is `field`. Returns the error for further checks.
inline std::optional<InputError> expectInputError(const std::function<void()>& f, const fs::path& file, const std::string& field) {
    try {
        f();
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(file.filename().string()), std::string::npos) << "message does not name the file: " << what;
        EXPECT_EQ(e.field(), field) << what;
        EXPECT_NE(what.find(field), std::string::npos) << "message does not name the field: " << what;
        return e;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected InputError(" << field << "), got another exception: " << e.what();
        return std::nullopt;
    }
    ADD_FAILURE() << "expected InputError(" << field << ") for " << file << ", nothing was thrown";
    return std::nullopt;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A small volume with distinct, non-trivial values in every voxel and dimension.
inline Volume sampleVolume(VolumeSize size, int dims) {
    std::vector<float> v(std::size_t(size.voxels() * dims));
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i) * 0.37f - 3.25f * float(i % 7) + 1e-3f * float(i % 3);
    return Volume(size, dims, std::move(v), "sample");
}

inline void expectSameVolume(const Volume& a, const Volume& b) {
    EXPECT_EQ(a.size(), b.size());
    EXPECT_EQ(a.dims(), b.dims());
    ASSERT_EQ(a.values().size(), b.values().size());
    EXPECT_EQ(std::memcmp(a.values().data(), b.values().data(), a.values().size() * sizeof(float)), 0) << "values differ";
    EXPECT_EQ(a.spacing(), b.spacing());
    EXPECT_EQ(a.origin(), b.origin());
}

} // namespace mvr::io::test
