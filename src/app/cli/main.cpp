// mvr — headless command-line host: inspect files, generate the phantom, render, benchmark.
#include "Commands.h"

#include "core/Error.h"

#include <iostream>
#include <map>
#include <string>

int main(int argc, char** argv) {
    CLI::App app{"mvr — multivariate volume renderer (headless)"};
    app.require_subcommand(1);
    std::map<std::string, mvr::cli::Action> commands;
    auto add = [&](const char* name, mvr::cli::Action (*reg)(CLI::App&)) { commands[name] = reg(app); };
    add("info", &mvr::cli::addInfoCommand);
    add("phantom", &mvr::cli::addPhantomCommand);
    add("settings", &mvr::cli::addSettingsCommand);
    add("modes", &mvr::cli::addModesCommand);
#ifdef MVR_HAVE_RENDER
    add("render", &mvr::cli::addRenderCommand);
    add("bench", &mvr::cli::addBenchCommand);
    add("bench-full", &mvr::cli::addBenchFullCommand);
    add("bench-surface", &mvr::cli::addBenchSurfaceCommand);
    add("bench-index", &mvr::cli::addBenchIndexCommand);
#endif
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        for (CLI::App* sub : app.get_subcommands()) return commands.at(sub->get_name())();
    } catch (const mvr::InputError& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
