// gaitspace: command-line entry point. Parsing only; every subcommand lives in its own file.
#include <iostream>

#include "commands.h"
#include "cli_util.h"

int main(int argc, char** argv) {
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
  gaitspace::cli::RegisterDemo(app, &run);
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
