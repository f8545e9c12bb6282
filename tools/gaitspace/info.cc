// gaitspace info CLIP.bvh [--json]: what a clip holds and how it was read.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::cli {

namespace {

struct InfoArgs {
  std::string path;
  bool json = false;
  ConventionFlags conventions;
  int segment = 0;
  double speed = 0;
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
  gait::GaitCycleOptions cycle_options;
  cycle_options.segment_index = args.segment;
  if (args.speed > 0) cycle_options.speed_mps = args.speed;
  const Expected<gait::GaitCycles> cycles = gait::FindGaitCycles(*m, cycle_options);
  // Asked for a segment or a speed, a clip that cannot give them is an error, not a description.
  if (!cycles && (args.segment > 0 || args.speed > 0)) return Fail(args.path + ": " + cycles.error());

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
  if (cycles) {
    const gait::WalkSegment& seg = cycles->segment;
    j["stride_period_s"] = seg.period_s;
    j["speed_mps"] = seg.speed_mps;
    j["in_place"] = seg.in_place;
    j["loop"] = seg.loop;
    j["root_speed_mps"] = seg.in_place ? cycles->own_root_speed_mps : seg.speed_mps;
    j["straightened"] = cycles->straightened;
    j["feet_speed_mps"] = cycles->feet_speed_mps;
    if (seg.loop) {
      j["loop_frames"] = cycles->loop_frames;
      j["seam_mismatch"] = cycles->seam_jump;
    }
    j["segment"] = {{"first_frame", seg.first_frame}, {"num_frames", seg.num_frames}, {"num_cycles", seg.num_cycles}};
    j["rule"] = cycles->rule;
    j["heel_strikes"] = {{"left", cycles->num_strikes[0]}, {"right", cycles->num_strikes[1]}};
    j["duty_factor"] = cycles->duty_factor;
    j["flight_fraction"] = cycles->flight_fraction;
    j["run"] = cycles->IsRun();
  } else {
    j["stride_period_s"] = nullptr;
    j["stride_period_note"] = cycles.error();
  }
  if (cycles && !cycles->segment.loop) {
    nlohmann::json segs = nlohmann::json::array();
    for (size_t i = 0; i < cycles->segments.size(); ++i) {
      const gait::GaitSegmentInfo& s = cycles->segments[i];
      segs.push_back({{"first_strike", s.first_strike}, {"last_strike", s.last_strike}, {"steps", s.num_steps},
                      {"strides", s.num_strides}, {"period_s", s.period_s}, {"speed_mps", s.speed_mps},
                      {"turn_deg", s.turn_deg}, {"duty_factor", s.duty_factor},
                      {"chosen", static_cast<int>(i) == cycles->chosen}});
    }
    j["segments"] = segs;
    nlohmann::json left = nlohmann::json::array();
    for (const gait::LeftOutPart& p : cycles->left_out) {
      left.push_back({{"first_frame", p.first_frame}, {"last_frame", p.last_frame}, {"why", p.why}});
    }
    j["left_out"] = left;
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
  if (!cycles) {
    std::printf("stride period   unknown: %s\n", cycles.error().c_str());
    return kExitOk;
  }
  const gait::WalkSegment& seg = cycles->segment;
  const double fps = m->clip.fps();
  std::printf("stride period   %.3f s, speed %.3f m/s%s\n", seg.period_s, seg.speed_mps,
              seg.in_place ? " (in place: inferred from the stance feet)" : "");
  std::printf("gait            frames %d-%d (%d strides): %s\n", seg.first_frame, seg.first_frame + seg.num_frames - 1,
              seg.num_cycles, cycles->rule.c_str());
  std::printf("contact         duty %.2f, flight %.0f %% of the frames: %s\n", cycles->duty_factor,
              100 * cycles->flight_fraction, cycles->IsRun() ? "a run" : "a walk");
  if (!seg.loop) {
    for (size_t i = 0; i < cycles->segments.size(); ++i) {
      const gait::GaitSegmentInfo& s = cycles->segments[i];
      std::printf("  segment %zu%s  %.1f-%.1f s, %d steps (%d strides), period %.3f s, %.2f m/s, turn %.0f deg, duty %.2f\n",
                  i + 1, static_cast<int>(i) == cycles->chosen ? "*" : " ", s.first_strike / fps, s.last_strike / fps,
                  s.num_steps, s.num_strides, s.period_s, s.speed_mps, s.turn_deg, s.duty_factor);
    }
    for (const gait::LeftOutPart& p : cycles->left_out) {
      std::printf("  left out   %.1f-%.1f s: %s\n", p.first_frame / fps, p.last_frame / fps, p.why.c_str());
    }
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
  sub->add_option("--segment", args->segment, "Describe the K-th walking segment found (default: the rule's)")->check(CLI::PositiveNumber);
  sub->add_option("--speed", args->speed, "Walking speed of a clip that walks in place, m/s (default: from the stance feet)")
      ->check(CLI::PositiveNumber);
  sub->callback([args, run] { *run = [args] { return RunInfo(*args); }; });
}

}  // namespace gaitspace::cli
