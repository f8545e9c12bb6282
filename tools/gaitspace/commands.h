// The gaitspace CLI's subcommands. Each Register* adds one subcommand to the app; the
// callback stored in *run executes it after parsing and returns the process exit code
// (DESIGN §5: 0 ok, 1 implausible / some failed, 2 bad input or usage).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace gaitspace::cli {

using Runner = std::function<int()>;

// Parses and runs one command line (arguments without the program name); the exit code.
int RunCommandLine(const std::vector<std::string>& args);

void RegisterInfo(CLI::App& app, Runner* run);
void RegisterConvert(CLI::App& app, Runner* run);
void RegisterSynth(CLI::App& app, Runner* run);
void RegisterDemo(CLI::App& app, Runner* run);
void RegisterFit(CLI::App& app, Runner* run);
void RegisterBlend(CLI::App& app, Runner* run);
void RegisterCheck(CLI::App& app, Runner* run);
void RegisterSweep(CLI::App& app, Runner* run);
void RegisterRender(CLI::App& app, Runner* run);
void RegisterView(CLI::App& app, Runner* run);
void RegisterPlot(CLI::App& app, Runner* run);
void RegisterReport(CLI::App& app, Runner* run);
void RegisterExport(CLI::App& app, Runner* run);
void RegisterMerge(CLI::App& app, Runner* run);
void RegisterExperiment(CLI::App& app, Runner* run);
void RegisterCrowd(CLI::App& app, Runner* run);

}  // namespace gaitspace::cli
