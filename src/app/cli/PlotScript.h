#pragma once
// The figures of `mvr bench` and `mvr bench-full` are drawn by `mvr-plot` (the matplotlib plotter
// of datasets-scripts: `mvr-plot bench|full CSV -o PNG`), an optional program: the CSVs are the
// benchmark's result, the PNG a view of them.
#include <filesystem>
#include <string>
#include <vector>

namespace mvr::cli {

// The program to run: $MVR_PLOT when it names an executable file, else `mvr-plot` found on $PATH;
// empty when neither is there. `why` (if given) then tells what was looked for.
std::string findPlotProgram(std::string* why = nullptr);

// Removes a stale `png` of an earlier run, then runs `PROGRAM kind csv -o png` (no shell: the
// arguments reach it unchanged). On success prints "wrote PNG" and returns true. Otherwise prints
// one line, "no plot: REASON; draw it with: mvr-plot KIND CSV -o PNG" (shell-quoted), to stderr and
// returns false; the caller's exit code does not depend on it.
bool drawPlot(const std::string& kind, const std::filesystem::path& csv, const std::filesystem::path& png);

// `s` as one word for a POSIX shell: unchanged when it holds only safe characters, else in single
// quotes (an embedded ' becomes '\'').
std::string shellQuote(const std::string& s);
// The words shell-quoted and joined by spaces.
std::string shellCommand(const std::vector<std::string>& words);

} // namespace mvr::cli
