// gaitspace convert IN.bvh OUT.bvh: rewrite a clip, optionally in another unit or up axis.
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::cli {

namespace {

struct ConvertArgs {
  std::string in, out;
  ConventionFlags input;
  std::string to_units, to_up;
};

int RunConvert(const ConvertArgs& args) {
  motion::ConventionOptions options;
  std::string error;
  if (!args.input.ToOptions(&options, &error)) return Fail(error);
  Expected<motion::Motion> m = motion::ReadMotion(args.in, options);
  if (!m) return Fail(m.error());
  motion::Conventions target = m->source;
  if (!args.to_units.empty() && !motion::ParseLengthUnit(args.to_units, &target.unit)) {
    return Fail("--to-units: unknown unit '" + args.to_units + "'");
  }
  if (!args.to_up.empty() && !motion::ParseUpAxis(args.to_up, &target.up)) {
    return Fail("--to-up: unknown axis '" + args.to_up + "'");
  }
  Expected<motion::Motion> converted = motion::ConvertConventions(*m, target);
  if (!converted) return Fail(args.in + ": " + converted.error());
  if (Status st = motion::WriteMotion(args.out, *converted); !st) return Fail(st.error());
  return kExitOk;
}

}  // namespace

void RegisterConvert(CLI::App& app, Runner* run) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* sub = app.add_subcommand("convert", "Rewrite a BVH clip, optionally in another unit or up axis");
  sub->add_option("in", args->in, "Input BVH file")->required();
  sub->add_option("out", args->out, "Output BVH file")->required();
  args->input.Add(sub);
  sub->add_option("--to-units", args->to_units, "Unit to write: m, cm, mm, inch, cmu (default: as read)")
      ->check(CLI::IsMember({"m", "cm", "mm", "inch", "in", "cmu"}, CLI::ignore_case));
  sub->add_option("--to-up", args->to_up, "Up axis to write: y or z (default: as read)")
      ->check(CLI::IsMember({"y", "z"}, CLI::ignore_case));
  sub->callback([args, run] { *run = [args] { return RunConvert(*args); }; });
}

}  // namespace gaitspace::cli
