#include "FuzzFile.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>
#include <unistd.h>

namespace mvr::fuzz {

const std::filesystem::path& folder() {
    static const std::filesystem::path dir = [] {
        std::error_code ec;
        std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                                                  : std::filesystem::temp_directory_path();
        std::filesystem::path d = base / ("mvr-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::atexit([] {
            std::error_code e;
            std::filesystem::remove_all(folder(), e);
        });
        return d;
    }();
    return dir;
}

std::filesystem::path writeFile(const std::string& name, const void* data, std::size_t size) {
    const std::filesystem::path p = folder() / name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (!f) std::abort();
    if (size && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    return p;
}

std::pair<std::string_view, std::string_view> splitAt(std::string_view in, std::string_view sep) {
    const std::size_t at = in.find(sep);
    if (at == std::string_view::npos) return {in, {}};
    return {in.substr(0, at), in.substr(at + sep.size())};
}

} // namespace mvr::fuzz
