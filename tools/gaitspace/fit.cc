// gaitspace fit CLIP.bvh... -o SET.json: fit one gait model per clip into a gait set.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_set.h"

namespace gaitspace::cli {

namespace {

struct FitArgs {
  std::vector<std::string> clips;
  std::vector<std::string> names;
  std::string out;
  std::string frames;
  int pcs = kDefaultPcs;
  int harmonics = kDefaultHarmonics;
  bool form_given = false;  // --pcs or --harmonics given: no run form
  bool json = false;
  bool strict = false;
  int segment = 0;
  double speed = 0;
  ConventionFlags conventions;
};

// "dataset-2_walk_normal_001.bvh" -> "normal": the file stem without a trailing _NNN take
// number, then its last '_'-separated word.
std::string DefaultName(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  const size_t last = stem.find_last_of('_');
  if (last != std::string::npos && last + 1 < stem.size() &&
      stem.find_first_not_of("0123456789", last + 1) == std::string::npos && last > 0) {
    stem = stem.substr(0, last);
  }
  const size_t word = stem.find_last_of('_');
  return word == std::string::npos ? stem : stem.substr(word + 1);
}

int RunFit(const FitArgs& args) {
  if (!args.names.empty() && args.names.size() != args.clips.size()) {
    return Fail("fit: give one --name per clip (" + std::to_string(args.clips.size()) + " clips, " +
                std::to_string(args.names.size()) + " names)");
  }
  motion::ConventionOptions conv;
  std::string error;
  if (!args.conventions.ToOptions(&conv, &error)) return Fail(error);
  gait::GaitFitOptions options;
  options.num_components = args.pcs;
  options.harmonics = args.harmonics;
  if (!args.frames.empty()) {
    int a = 0, b = 0;
    char colon = 0;
    if (std::sscanf(args.frames.c_str(), "%d%c%d", &a, &colon, &b) != 3 || colon != ':') {
      return Fail("--frames: '" + args.frames + "' is not A:B");
    }
    options.cycles.segment.frames = std::make_pair(a, b);
  }
  options.cycles.segment_index = args.segment;
  if (args.speed > 0) options.cycles.speed_mps = args.speed;
  if (!options.IsValid(&error)) return Fail(error);

  // Clips that share a name are one style, fitted together (in the order first named).
  std::vector<std::string> names;
  std::vector<std::vector<size_t>> groups;
  for (size_t i = 0; i < args.clips.size(); ++i) {
    const std::string name = args.names.empty() ? DefaultName(args.clips[i]) : args.names[i];
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      names.push_back(name);
      groups.push_back({i});
    } else {
      groups[static_cast<size_t>(it - names.begin())].push_back(i);
    }
  }

  gait::GaitSet set;
  nlohmann::json report = nlohmann::json::array();
  std::vector<std::string> dropped;
  for (size_t g = 0; g < groups.size(); ++g) {
    std::vector<motion::Motion> motions;
    std::vector<const motion::Motion*> pointers;
    int runs = 0;
    nlohmann::json files = nlohmann::json::array();
    for (size_t i : groups[g]) {
      Expected<motion::Motion> m = motion::ReadMotion(args.clips[i], conv);
      if (!m) return Fail(m.error());
      // A clip without a gait to find is named and left out; the others are fitted.
      Expected<gait::GaitCycles> c = gait::FindGaitCycles(*m, options.cycles);
      if (!c) {
        if (args.strict || args.clips.size() == 1) return Fail(args.clips[i] + ": " + c.error());
        std::fprintf(stderr, "%s: left out: %s\n", args.clips[i].c_str(), c.error().c_str());
        dropped.push_back(args.clips[i]);
        continue;
      }
      runs += c->IsRun();
      motions.push_back(std::move(m).value());
      files.push_back(args.clips[i]);
    }
    if (motions.empty()) continue;
    // A style whose clips run (most of them) gets the run form unless the form was given.
    const bool run_form = !args.form_given && 2 * runs > static_cast<int>(motions.size());
    options.num_components = run_form ? kRunPcs : args.pcs;
    options.harmonics = run_form ? kRunHarmonics : args.harmonics;
    for (const motion::Motion& m : motions) pointers.push_back(&m);
    options.name = names[g];
    options.space = set.space;
    gait::GaitFitSummary summary;
    Expected<gait::GaitModel> model = gait::FitGait(pointers, options, &summary);
    // One clip: errors name it; several: the message says which ("clip 2: ...").
    const std::string where = motions.size() == 1 ? files[0].get<std::string>() : "gait '" + names[g] + "'";
    if (!model) {
      // Several clips: "clip K: ..." counts the clips fitted; name the file instead.
      std::string message = model.error();
      int k = 0;
      if (motions.size() > 1 && std::sscanf(message.c_str(), "clip %d: ", &k) == 1 && k >= 1 &&
          k <= static_cast<int>(files.size())) {
        message = files[static_cast<size_t>(k - 1)].get<std::string>() + ": " + message.substr(message.find(": ") + 2);
      }
      return Fail(where + ": " + message);
    }
    if (Status st = set.Add(std::move(model).value(), summary); !st) return Fail(where + ": " + st.error());
    report.push_back({{"name", options.name},
                      {"files", files},
                      {"frames", {summary.first_frame, summary.first_frame + summary.num_frames}},
                      {"cycles", summary.num_cycles},
                      {"period_s", summary.period_s},
                      {"frequency_hz", summary.frequency_hz},
                      {"speed_mps", summary.speed_mps},
                      {"variance_explained", summary.variance_explained},
                      {"fit_r2", summary.fit_r2},
                      {"rms_angle_error_deg", summary.rms_angle_error_deg},
                      {"rms_position_error_m", summary.rms_position_error_m},
                      {"compression_ratio", summary.compression_ratio},
                      {"stance_foot_error_m", summary.stance_foot_error_m},
                      {"data_skate_m_per_m", summary.data_skate_m_per_m},
                      {"model_skate_m_per_m", summary.model_skate_m_per_m},
                      {"run_form", run_form},
                      {"pcs", options.num_components},
                      {"harmonics", options.harmonics}});
    if (!args.json) {
      std::printf("%-12s %s%s%s\n", options.name.c_str(), summary.BriefReport().c_str(),
                  motions.size() > 1 ? (", " + std::to_string(motions.size()) + " clips").c_str() : "",
                  run_form ? (", a run: " + std::to_string(kRunPcs) + " PCs x " + std::to_string(kRunHarmonics) +
                              " harmonics").c_str()
                           : "");
    }
  }
  if (set.gaits.empty()) return Fail("no clip could be fitted (" + std::to_string(dropped.size()) + " left out)");
  if (Status st = gait::WriteGaitSet(args.out, set); !st) return Fail(st.error());
  if (args.json) std::cout << nlohmann::json{{"set", args.out}, {"gaits", report}, {"left_out", dropped}}.dump(2) << "\n";
  if (!dropped.empty()) {
    std::fprintf(stderr, "%zu of %zu clip(s) left out; the set holds the rest (--strict makes this an error)\n", dropped.size(),
                 args.clips.size());
    return kExitSomeFailed;
  }
  return kExitOk;
}

}  // namespace

void RegisterFit(CLI::App& app, Runner* run) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* sub = app.add_subcommand("fit", "Fit a gait model (PCA + sines, Troje 2002) to each clip into a gait set");
  sub->add_option("clips", a->clips, "BVH walk clips (one skeleton)")->required();
  sub->add_option("-o,--output", a->out, "Gait set JSON to write")->required();
  sub->add_option("--pcs", a->pcs, "Principal components K (a run, unless --pcs or --harmonics is given: 16)")
      ->capture_default_str();
  sub->add_option("--harmonics", a->harmonics,
                  "H: harmonics 1..H per component; 0: the paper's sines (1,1,2,2; with --pcs 4 the paper's form); a run, "
                  "unless --pcs or --harmonics is given: 8")
      ->capture_default_str();
  sub->add_option("--frames", a->frames, "Fit frames A:B instead of the detected steady segment");
  sub->add_option("--name", a->names, "Gait names, one per clip (default: from the file name); clips with one name are fitted together");
  sub->add_flag("--json", a->json, "Print the fit summaries as JSON");
  sub->add_option("--segment", a->segment, "Fit the K-th walking segment of each clip (`info` lists them; default: the most strides)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--speed", a->speed, "Clips that walk in place: their walking speed, m/s (default: from the stance feet)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--strict", a->strict, "Fail (exit 2) if any clip cannot be fitted, instead of leaving it out (exit 1)");
  a->conventions.Add(sub);
  sub->callback([a, run, sub] {
    a->form_given = sub->count("--pcs") > 0 || sub->count("--harmonics") > 0;
    *run = [a] { return RunFit(*a); };
  });
}

}  // namespace gaitspace::cli
