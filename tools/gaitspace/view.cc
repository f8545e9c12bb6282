// gaitspace view SET.json [...]: starts the interactive viewer (tools/viewer/), a program of
// its own so that the CLI does not link GLFW (DESIGN §1); every argument is passed on.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "cli_util.h"
#include "commands.h"

namespace gaitspace::cli {

namespace {

constexpr const char* kViewerName = "gaitspace-viewer";

int RunView(const std::vector<std::string>& args) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path viewer = ec ? std::filesystem::path(kViewerName) : self.parent_path() / kViewerName;
  std::vector<std::string> argv_s = {viewer.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  return Fail("view: cannot start " + viewer.string() + ": " + std::strerror(errno) +
              " (build with -DGAITSPACE_BUILD_VIEWER=ON)");
}

}  // namespace

void RegisterView(CLI::App& app, Runner* run) {
  auto args = std::make_shared<std::vector<std::string>>();
  CLI::App* sub = app.add_subcommand("view", "Interactive viewer: weight sliders, physics, overlays (see view --help)");
  sub->prefix_command();
  sub->set_help_flag();
  sub->allow_extras();
  sub->callback([sub, args, run] {
    *args = sub->remaining();
    *run = [args] { return RunView(*args); };
  });
}

}  // namespace gaitspace::cli
