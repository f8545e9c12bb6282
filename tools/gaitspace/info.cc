// gaitspace info CLIP.bvh [--json]: what a clip holds and how it was read.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::cli {

namespace {

struct InfoArgs {
  std::string path;
  bool json = false;
  ConventionFlags conventions;
};

// Rotation order of a joint as a string ("ZXY"), or its channel list when not three rotations.
std::string RotationOrder(const motion::Joint& j) {
  std::string order;
  for (motion::Channel c : j.channels) {
    if (motion::IsRotation(c)) order += static_cast<char>('X' + motion::ChannelAxis(c));
  }
  return order;
}

int RunInfo(const InfoArgs& args) {
  motion::ConventionOptions options;
  std::string error;
  if (!args.conventions.ToOptions(&options, &error)) return Fail(error);
  Expected<motion::Motion> m = motion::ReadMotion(args.path, options);
  if (!m) return Fail(m.error());
  const motion::Skeleton& sk = m->skeleton;
  int end_sites = 0;
  std::map<std::string, int> orders;
  for (const motion::Joint& j : sk.joints()) {
    if (j.end_site) {
      ++end_sites;
    } else {
      ++orders[RotationOrder(j)];
    }
  }
  const motion::BodyMeasures body = motion::MeasureBody({m->skeleton, m->clip}, m->X_WS());
  const Expected<gait::StridePeriod> period = gait::EstimateStridePeriod(*m);

  nlohmann::json j;
  j["file"] = args.path;
  j["joints"] = sk.num_joints() - end_sites;
  j["end_sites"] = end_sites;
  j["channels"] = sk.num_channels();
  j["frames"] = m->clip.num_frames;
  j["frame_time_s"] = m->clip.frame_time;
  j["fps"] = m->clip.fps();
  j["duration_s"] = m->clip.duration();
  j["units"] = motion::LengthUnitName(m->source.unit);
  j["units_detected"] = m->source.unit_detected;
  j["up"] = motion::UpAxisName(m->source.up);
  j["up_detected"] = m->source.up_detected;
  j["rotation_orders"] = orders;
  j["standing_height_m"] = body.standing_height;
  j["pelvis"] = body.pelvis >= 0 ? nlohmann::json(sk.joint(body.pelvis).name) : nlohmann::json(nullptr);
  j["pelvis_height_m"] = body.pelvis_height;
  if (period) {
    j["stride_period_s"] = period->period_s;
    j["stride_period_correlation"] = period->correlation;
  } else {
    j["stride_period_s"] = nullptr;
    j["stride_period_note"] = period.error();
  }
  nlohmann::json names = nlohmann::json::array();
  for (const motion::Joint& jt : sk.joints()) {
    if (!jt.end_site) names.push_back(jt.name);
  }
  j["joint_names"] = names;

  if (args.json) {
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::string order_text;
  for (const auto& [order, count] : orders) {
    order_text += (order_text.empty() ? "" : ", ") + (order.empty() ? std::string("none") : order) + " x" + std::to_string(count);
  }
  std::printf("file            %s\n", args.path.c_str());
  std::printf("joints          %d (+%d end sites), %d channels; rotation orders: %s\n",
              sk.num_joints() - end_sites, end_sites, sk.num_channels(), order_text.c_str());
  std::printf("frames          %d at %.4g fps, %.3f s\n", m->clip.num_frames, m->clip.fps(), m->clip.duration());
  std::printf("units           %s (%s)\n", std::string(motion::LengthUnitName(m->source.unit)).c_str(),
              m->source.unit_detected ? "detected" : "given");
  std::printf("up axis         %s (%s)\n", std::string(motion::UpAxisName(m->source.up)).c_str(),
              m->source.up_detected ? "detected" : "given");
  if (body.pelvis >= 0) {
    std::printf("standing height %.3f m (pelvis '%s' %.3f m above the floor)\n", body.standing_height,
                sk.joint(body.pelvis).name.c_str(), body.pelvis_height);
  } else {
    std::printf("standing height %.3f m (joint spread; no pelvis found)\n", body.standing_height);
  }
  if (period) {
    std::printf("stride period   %.3f s (autocorrelation %.2f)\n", period->period_s, period->correlation);
  } else {
    std::printf("stride period   unknown: %s\n", period.error().c_str());
  }
  return kExitOk;
}

}  // namespace

void RegisterInfo(CLI::App& app, Runner* run) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* sub = app.add_subcommand("info", "Describe a BVH clip: skeleton, frames, units, height, stride period");
  sub->add_option("clip", args->path, "BVH file")->required();
  sub->add_flag("--json", args->json, "Print JSON to stdout");
  args->conventions.Add(sub);
  sub->callback([args, run] { *run = [args] { return RunInfo(*args); }; });
}

}  // namespace gaitspace::cli
