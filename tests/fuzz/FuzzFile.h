#pragma once
// The readers take paths: each fuzz input is written to a file of a private folder in /dev/shm
// (or $TMPDIR) with the name the reader needs, and the folder is removed at exit.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace mvr::fuzz {

// The folder of this fuzzer process (created on first use).
const std::filesystem::path& folder();
// Writes bytes to folder()/name (replacing it) and returns the path.
std::filesystem::path writeFile(const std::string& name, const void* data, std::size_t size);
inline std::filesystem::path writeFile(const std::string& name, std::string_view s) {
    return writeFile(name, s.data(), s.size());
}
// Splits at the first occurrence of `sep` (the whole input and "" when there is none).
std::pair<std::string_view, std::string_view> splitAt(std::string_view in, std::string_view sep);

} // namespace mvr::fuzz
