#pragma once
// Small parsing helpers shared by the CLI commands.
#include "core/Median.h"      // median (mvr::, found from mvr::cli)
#include "core/Phantom.h"
#include "core/RenderSettings.h"
#include "core/Scene.h"
#include "core/SplitCommas.h" // splitCommas
#ifdef MVR_HAVE_RENDER
#include "render/HeadlessContext.h"
#endif

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace CLI {
class App;
}

namespace mvr::cli {

// "WxH" → (W, H); throws CLI::ValidationError naming `option` with the expected form.
std::pair<int, int> parseSize(const std::string& s, const std::string& option = "--size");
RenderMode parseModeOption(const std::string& s);
// --set key=value (repeatable): checks each assignment against the settings schema without a
// scene (so a typo fails before loading), then applySettings() writes them into the scene's
// settings and validates the result. Throws CLI::ValidationError naming the option.
void checkSettingAssignments(const std::vector<std::string>& assignments);
void applySettings(Scene& scene, const std::vector<std::string>& assignments);
// Adds the repeatable --set option to a command.
void addSetOption(CLI::App* cmd, std::vector<std::string>& assignments);
#ifdef MVR_HAVE_RENDER
// Adds --gl to a command. Its help lists the backends this build has; a typo or a backend the build
// lacks fails the parse with a message naming the available ones.
void addGlOption(CLI::App* cmd, std::string& gl);
// The backend --gl names, or defaultGlBackend() ($MVR_GL, else EGL, else OSMesa) when it is empty.
GlBackend glBackendOption(const std::string& gl);
#endif
// --phantom N[,D]: generates the phantom (core/Phantom) as an in-memory scene, with the camera
// `mvr phantom` writes; throws CLI::ValidationError for a bad spec.
Scene phantomSceneOption(const std::string& spec);
// The same option's parameters alone (checked as phantomSceneOption checks them).
PhantomParams phantomOption(const std::string& spec);
// The phantom N³ × D holds N³·D·4 bytes of voxel values (the embedding, mask and labels add 10
// bytes per voxel). Throws CLI::ValidationError naming `options` and the byte count when the values
// exceed phantomByteLimit(), instead of failing later with a bare std::bad_alloc.
void checkPhantomBytes(int size, int dims, const std::string& options);
// min(Volume::kMaxValues floats (64 GiB), this machine's physical memory).
std::int64_t phantomByteLimit();
// Progress of long full-data work (index builds, position runs) on stderr: on a terminal a bar
// redrawn in place per percent (the first one starts on a new line, as the caller's stdout line
// may be unfinished), otherwise plain lines without \r: a stage's start and end and, in between,
// a line per 10 % at most every 5 s. `prefix` leads each line (e.g. "[full-data]").
// The same type as ann::ProgressFn (CliCommon builds without the ann library too).
std::function<void(double fraction, const std::string& stage)> stderrProgress(std::string prefix);
// stderrProgress's printer for any stream, terminal or not (tests drive it directly).
std::function<void(double fraction, const std::string& stage)> progressPrinter(std::string prefix, std::FILE* out,
                                                                               bool terminal, double minSeconds = 5.0);
// One progress line: "prefix stage  [#####.......]  42 %" (the bar only for a terminal).
std::string progressLine(const std::string& prefix, const std::string& stage, double fraction, bool bar);

} // namespace mvr::cli
