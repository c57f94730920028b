#include "bench/PeakRss.h"

#include <fstream>
#include <sstream>
#include <string>

namespace mvr::bench {

bool resetPeakRss() {
    std::ofstream f("/proc/self/clear_refs");
    if (!f) return false;
    f << "5";
    f.flush();
    return bool(f);
}

namespace {
// The value of a "Name:  N kB" line of /proc/self/status in bytes, or −1.
std::int64_t statusBytes(const std::string& name) {
    std::ifstream f("/proc/self/status");
    for (std::string line; std::getline(f, line);) {
        if (line.rfind(name, 0) != 0) continue;
        std::istringstream in(line.substr(name.size()));
        long long kb = -1;
        std::string unit;
        in >> kb >> unit;
        return in && unit == "kB" && kb >= 0 ? std::int64_t(kb) * 1024 : -1;
    }
    return -1;
}
} // namespace

std::int64_t peakRssBytes() { return statusBytes("VmHWM:"); }

std::int64_t currentRssBytes() { return statusBytes("VmRSS:"); }

} // namespace mvr::bench
