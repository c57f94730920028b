#pragma once
// Sub-commands of the `mvr` CLI. Each registers its options on the parser and returns the
// action to run when it was chosen; actions return the process exit code.
#include <CLI/CLI.hpp>

#include <functional>

namespace mvr::cli {

using Action = std::function<int()>;

Action addInfoCommand(CLI::App& app);
Action addPhantomCommand(CLI::App& app);
Action addSettingsCommand(CLI::App& app); // SchemaCommands.cpp
Action addModesCommand(CLI::App& app);
#ifdef MVR_HAVE_RENDER
Action addRenderCommand(CLI::App& app);
Action addBenchCommand(CLI::App& app);
Action addBenchFullCommand(CLI::App& app); // BenchFullCommand.cpp: the full-data pipeline
Action addBenchSurfaceCommand(CLI::App& app);
Action addBenchIndexCommand(CLI::App& app); // BenchIndexCommand.cpp: index build time/memory against N // BenchSurfaceCommand.cpp: material-surfacenets vs material-mc
#endif

} // namespace mvr::cli
