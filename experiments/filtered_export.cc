#include "experiments/filtered_export.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "experiments/sweep.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"
#include "gaitspace/motion/gltf_writer.h"
#include "gaitspace/motion/motion.h"
#include "controllers/subject.h"
#include "gaitspace/base/exact_number.h"
#include "gaitspace/physics/judged_motion.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {

namespace {

double Relative(double room, double bound) { return bound != 0 ? room / std::abs(bound) : room; }

// An export into a folder that holds an earlier one replaces it: the earlier selection's BVH
// files and set.json go first, so no blend of another selection is left behind.
constexpr char kGltfFile[] = "blends.glb";  // --format gltf: every blend, one animation each

Status RemovePreviousExport(const std::string& dir) {
  const std::filesystem::path sel = std::filesystem::path(dir) / "selection.json";
  std::error_code ec;
  if (!std::filesystem::exists(sel, ec)) return Status::Ok();
  Expected<std::string> text = base::ReadTextFile(sel.string(), 1 << 28);
  if (!text) return Error{text.error()};
  try {
    const nlohmann::json previous = nlohmann::json::parse(*text);  // kept alive over the loop
    std::vector<std::string> files;  // BVH exports name a file per blend, glTF ones one file
    for (const nlohmann::json& b : previous.at("blends")) {
      if (b.contains("bvh")) files.push_back(b.at("bvh").get<std::string>());
    }
    if (previous.contains("gltf")) files.push_back(previous.at("gltf").get<std::string>());
    for (const std::string& f : files) {
      if (f.find('/') != std::string::npos) return Error{sel.string() + ": '" + f + "' is not a file name"};
      std::filesystem::remove(std::filesystem::path(dir) / f, ec);
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{sel.string() + ": not an export's selection (" + std::string(e.what()) + ")"};
  }
  std::filesystem::remove(std::filesystem::path(dir) / "set.json", ec);
  return Status::Ok();
}

}  // namespace

std::optional<double> PlausibleMargin(const PointResult& row, const physics::ThresholdTable& thresholds) {
  const std::span<const physics::MetricInfo> all = physics::AllMetrics();
  std::optional<double> margin;
  for (size_t i = 0; i < all.size() && i < row.metrics.size(); ++i) {
    const physics::Threshold* t = thresholds.Find(all[i].name);
    if (!t || !row.metrics[i]) continue;
    const double v = *row.metrics[i];
    for (const std::optional<double>& m : {t->max ? std::optional<double>(Relative(*t->max - v, *t->max)) : std::nullopt,
                                           t->min ? std::optional<double>(Relative(v - *t->min, *t->min)) : std::nullopt}) {
      if (m) margin = margin ? std::min(*margin, *m) : *m;
    }
  }
  return margin;
}

bool ExportOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (out_dir.empty()) return fail("export: no output folder given (-o DIR/)");
  if (!std::isfinite(min_margin)) return fail("--min-margin must be a finite number");
  if (format != "bvh" && format != "gltf") return fail("--format: expected bvh or gltf, not '" + format + "'");
  gait::GaitSamplingOptions so;
  so.cycles = cycles;
  so.fps = fps;
  return so.IsValid(error);
}

Expected<std::vector<ExportedBlend>> ExportPlausible(const ResultsCsvContents& csv, const gait::GaitSet& set,
                                                     std::string_view set_bytes, const ExportOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) return Error{why};
  if (GaitNames(set) != csv.gait_names) return Error{o.set_path + ": its gaits are not the sweep's (" + o.csv_path + ")"};
  if (const std::string* fp = csv.metadata.Get("set"); fp && *fp != Fingerprint(set_bytes)) {
    return Error{o.set_path + ": not the gait set " + o.csv_path + " was swept with (fingerprint " +
                 Fingerprint(set_bytes) + ", the sweep's " + *fp + ")"};
  }
  Expected<physics::ThresholdTable> thresholds = MetadataThresholds(csv.metadata);
  if (!thresholds) return Error{o.csv_path + ":1: " + thresholds.error()};
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) return Error{o.out_dir + ": cannot create: " + ec.message()};
  if (Status st = RemovePreviousExport(o.out_dir); !st) return Error{st.error()};

  // The files hold the motion the sweep judged: its feet cleaned, unless it judged raw feet
  // (metadata feet=raw), on the humanoid of its mass.
  controllers::JudgeOptions judge;
  judge.forward.reset();
  if (Status st = ApplyJudgeFields(csv.metadata, &judge.check); !st) return Error{o.csv_path + ":1: " + st.error()};
  Expected<controllers::Subject> subject = controllers::Subject::FromSet(set, judge, o.set_path);
  if (!subject) return Error{subject.error()};
  std::vector<ExportedBlend> chosen;
  std::vector<motion::Motion> motions;  // glTF: every blend, written as one file at the end
  gait::GaitSet out_set;
  nlohmann::json blends = nlohmann::json::array();
  const std::span<const physics::MetricInfo> all = physics::AllMetrics();
  for (const PointResult& row : csv.rows) {
    if (!row.plausible()) continue;
    const std::optional<double> margin = PlausibleMargin(row, *thresholds);
    if (!margin || *margin < o.min_margin) continue;
    ExportedBlend e{"blend_" + std::to_string(row.id), &row, *margin};
    Expected<gait::PostureSeries> blend = gait::BlendGaits(set, row.weights);
    if (!blend) return Error{o.csv_path + ": row " + std::to_string(row.id) + " (" + row.key + "): " + blend.error()};
    gait::GaitSamplingOptions so;
    so.cycles = o.cycles;
    so.fps = o.fps;
    Expected<physics::JudgedMotion> m = subject->SampleJudged(row.weights, so);
    if (!m) return Error{o.csv_path + ": row " + std::to_string(row.id) + ": " + m.error()};
    const std::string bvh = e.name + ".bvh";
    if (o.format == "bvh") {
      if (Status st = motion::WriteMotion((std::filesystem::path(o.out_dir) / bvh).string(), m->motion); !st) {
        return Error{st.error()};
      }
    }
    if (Status st = out_set.Add(gait::GaitModel::FromSeries(e.name, set.space, *blend)); !st) return Error{st.error()};
    nlohmann::json weights = nlohmann::json::object(), metrics = nlohmann::json::object();
    for (size_t g = 0; g < csv.gait_names.size(); ++g) weights[csv.gait_names[g]] = row.weights[g];
    for (size_t i = 0; i < all.size(); ++i) {
      if (row.metrics[i]) metrics[std::string(all[i].name)] = *row.metrics[i];
    }
    blends.push_back({{"name", e.name}, {"id", row.id}, {"key", row.key}, {"weights", weights}, {"margin", *margin},
                      {"verdict", std::string(PointVerdictName(row.verdict))}, {"metrics", metrics},
                      {o.format == "bvh" ? "bvh" : "animation", o.format == "bvh" ? bvh : e.name},
                      {"feet", m->cleaned ? std::string("cleaned") : m->why.empty() ? std::string("raw") : "raw: " + m->why}});
    chosen.push_back(e);
    if (o.format == "gltf") motions.push_back(std::move(m->motion));
  }
  const std::filesystem::path dir(o.out_dir);
  if (o.format == "gltf" && !motions.empty()) {
    std::vector<motion::GltfAnimation> animations;
    for (size_t i = 0; i < motions.size(); ++i) animations.push_back({chosen[i].name, &motions[i].clip});
    const std::string glb = (dir / kGltfFile).string();
    if (Status st = motion::WriteGltfFile(glb, motions[0].skeleton, motions[0].source.up, animations); !st) {
      return Error{st.error()};
    }
  }
  nlohmann::json meta = nlohmann::json::object();
  for (const auto& [n, v] : csv.metadata.fields) meta[n] = v;
  const nlohmann::json selection = {{"source_csv", o.csv_path}, {"set", o.set_path},     {"sweep_metadata", meta},
                                    {"min_margin", o.min_margin}, {"cycles", o.cycles}, {"fps", o.fps},
                                    {"rows", csv.rows.size()},    {"exported", chosen.size()}, {"blends", blends}};
  nlohmann::json written = selection;
  if (o.format == "gltf" && !motions.empty()) written["gltf"] = kGltfFile;
  if (Status st = base::WriteTextFile((dir / "selection.json").string(), written.dump(2) + "\n"); !st) return Error{st.error()};
  if (!chosen.empty()) {
    if (Status st = gait::WriteGaitSet((dir / "set.json").string(), out_set); !st) return Error{st.error()};
  }
  return chosen;
}

}  // namespace gaitspace::experiments
