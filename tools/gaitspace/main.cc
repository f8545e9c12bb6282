// gaitspace: command-line entry point. Parsing only; every subcommand lives in its own file.
#include <iostream>

#include <mujoco/mujoco.h>

#include "commands.h"
#include "cli_util.h"

namespace {

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory; the
// check reports warnings itself (as "unstable" reasons), so one line on stderr is enough.
void MuJoCoWarning(const char* message) { std::cerr << "gaitspace: MuJoCo warning: " << message << "\n"; }

}  // namespace

int main(int argc, char** argv) {
  mju_user_warning = MuJoCoWarning;
  CLI::App app{"gaitspace: fit, blend and physically check walk animations"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gaitspace 0.1.0");
  gaitspace::cli::Runner run;
  gaitspace::cli::RegisterInfo(app, &run);
  gaitspace::cli::RegisterConvert(app, &run);
  gaitspace::cli::RegisterSynth(app, &run);
  gaitspace::cli::RegisterFit(app, &run);
  gaitspace::cli::RegisterBlend(app, &run);
  gaitspace::cli::RegisterCheck(app, &run);
  gaitspace::cli::RegisterSweep(app, &run);
  gaitspace::cli::RegisterDemo(app, &run);
  gaitspace::cli::RegisterRender(app, &run);
  gaitspace::cli::RegisterView(app, &run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "gaitspace: " << e.what() << " (see --help)\n";
    return gaitspace::cli::kExitBadInput;
  }
  return run ? run() : gaitspace::cli::kExitBadInput;
}
