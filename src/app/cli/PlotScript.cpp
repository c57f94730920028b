#include "PlotScript.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <system_error>
#include <unistd.h>

extern char** environ;

namespace mvr::cli {

namespace {

bool isExecutableFile(const std::string& p) {
    struct stat st {};
    return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

} // namespace

std::string shellQuote(const std::string& s) {
    bool safe = !s.empty();
    for (char c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_-./=:,+@%", c))) safe = false;
    if (safe) return s;
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string shellCommand(const std::vector<std::string>& words) {
    std::string out;
    for (const std::string& w : words) out += (out.empty() ? "" : " ") + shellQuote(w);
    return out;
}

std::string findPlotProgram(std::string* why) {
    std::string reason;
    if (const char* env = std::getenv("MVR_PLOT"); env && *env) {
        if (isExecutableFile(env)) return env;
        reason = std::string("MVR_PLOT=") + env + " is not an executable file and ";
    }
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "";
    for (std::size_t start = 0; start <= dirs.size();) {
        const std::size_t end = std::min(dirs.find(':', start), dirs.size());
        const std::string dir = dirs.substr(start, end - start);
        const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/mvr-plot";
        if (isExecutableFile(candidate)) return candidate;
        start = end + 1;
    }
    if (why) *why = reason + "mvr-plot not found on PATH (install datasets-scripts, or set MVR_PLOT)";
    return {};
}

bool drawPlot(const std::string& kind, const std::filesystem::path& csv, const std::filesystem::path& png) {
    // The caller's buffered stdout first, so this function's lines (and mvr-plot's) come after it.
    std::fflush(stdout);
    const std::vector<std::string> words{"mvr-plot", kind, csv.string(), "-o", png.string()};
    auto fail = [&](const std::string& reason) {
        std::fprintf(stderr, "no plot: %s; draw it with: %s\n", reason.c_str(), shellCommand(words).c_str());
        return false;
    };
    // An earlier run's figure must not pass for this run's when the drawing fails.
    std::error_code ec;
    std::filesystem::remove(png, ec);
    if (ec) return fail(png.string() + ": cannot remove the earlier figure: " + ec.message());
    std::string why;
    const std::string program = findPlotProgram(&why);
    if (program.empty()) return fail(why);

    std::vector<std::string> args = words;
    args[0] = program;
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (const int err = ::posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ); err != 0)
        return fail("cannot run " + program + ": " + std::strerror(err));
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return fail("waiting for " + program + ": " + std::strerror(errno));
    if (WIFSIGNALED(status)) return fail(program + " was killed by signal " + std::to_string(WTERMSIG(status)));
    if (WEXITSTATUS(status) != 0)
        return fail(program + " failed with exit status " + std::to_string(WEXITSTATUS(status)));
    if (!std::filesystem::is_regular_file(png, ec)) return fail(program + " exited 0 but wrote no " + png.string());
    std::printf("wrote %s\n", png.string().c_str());
    return true;
}

} // namespace mvr::cli
