// gaitspace: command-line entry point. Parsing only; every subcommand lives in its own file.
#include <iostream>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "commands.h"
#include "cli_util.h"
#include "mpi_ranks.h"

namespace {

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory; the
// check reports warnings itself (as "unstable" reasons), so one line on stderr is enough.
// One insertion per warning, so that warnings of parallel workers do not interleave mid-line.
void MuJoCoWarning(const char* message) { std::cerr << ("gaitspace: MuJoCo warning: " + std::string(message) + "\n"); }

}  // namespace

namespace gaitspace::cli {

int RunCommandLine(const std::vector<std::string>& args) {
  CLI::App app{"gaitspace: fit, blend and physically check walk animations"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gaitspace 0.1.0");
  Runner run;
  RegisterInfo(app, &run);
  RegisterConvert(app, &run);
  RegisterSynth(app, &run);
  RegisterFit(app, &run);
  RegisterBlend(app, &run);
  RegisterCheck(app, &run);
  RegisterSweep(app, &run);
  RegisterPlot(app, &run);
  RegisterReport(app, &run);
  RegisterExport(app, &run);
  RegisterMerge(app, &run);
  RegisterExperiment(app, &run);
  RegisterCrowd(app, &run);
  RegisterDemo(app, &run);
  RegisterRender(app, &run);
  RegisterView(app, &run);
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "gaitspace: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  return run ? run() : kExitBadInput;
}

}  // namespace gaitspace::cli

int main(int argc, char** argv) {
  mju_user_warning = MuJoCoWarning;
  gaitspace::cli::InitRanks(&argc, &argv);
  const int rc = gaitspace::cli::RunCommandLine(std::vector<std::string>(argv + 1, argv + argc));
  gaitspace::cli::FinalizeRanks();
  return rc;
}
