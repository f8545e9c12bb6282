#include "gaitspace/gait/gait_set.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"

namespace gaitspace::gait {

namespace {

using nlohmann::json;
constexpr const char* kFormat = "gaitspace-gait-set";

json Numbers(const Eigen::VectorXd& v) { return json(std::vector<double>(v.data(), v.data() + v.size())); }

// Reads JSON fields with errors that name the file and the field path.
class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  Error Fail(const std::string& path, const std::string& what) const {
    return Error{std::string(source_) + ": " + path + ": " + what};
  }
  Expected<const json*> Field(const json& j, const std::string& path, const char* key) const {
    if (!j.is_object()) return Fail(path, "expected an object");
    auto it = j.find(key);
    if (it == j.end()) return Fail(path + "." + key, "missing");
    return &*it;
  }
  Expected<double> Number(const json& j, const std::string& path) const {
    if (!j.is_number()) return Fail(path, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) return Fail(path, "not finite");
    return v;
  }
  Expected<std::vector<double>> Numbers(const json& j, const std::string& path, long expected_size) const {
    if (!j.is_array()) return Fail(path, "expected an array of numbers");
    if (expected_size >= 0 && static_cast<long>(j.size()) != expected_size) {
      return Fail(path, "expected " + std::to_string(expected_size) + " numbers, found " + std::to_string(j.size()));
    }
    std::vector<double> out;
    for (size_t i = 0; i < j.size(); ++i) {
      Expected<double> v = Number(j[i], path + "[" + std::to_string(i) + "]");
      if (!v) return std::move(v).take_error();
      out.push_back(*v);
    }
    return out;
  }

 private:
  std::string_view source_;
};

#define GS_TRY(var, expr)                  \
  auto var##_result = (expr);              \
  if (!var##_result) return std::move(var##_result).take_error(); \
  auto& var = *var##_result

json SummaryJson(const GaitFitSummary& s) {
  return json{{"first_frame", s.first_frame},
              {"num_frames", s.num_frames},
              {"num_cycles", s.num_cycles},
              {"num_clips", s.num_clips},
              {"period_s", s.period_s},
              {"frequency_hz", s.frequency_hz},
              {"speed_mps", s.speed_mps},
              {"variance_explained", s.variance_explained},
              {"fit_r2", s.fit_r2},
              {"rms_angle_error_deg", s.rms_angle_error_deg},
              {"rms_position_error_m", s.rms_position_error_m},
              {"compression_ratio", s.compression_ratio},
              {"stance_foot_error_m", s.stance_foot_error_m},
              {"data_skate_m_per_m", s.data_skate_m_per_m},
              {"model_skate_m_per_m", s.model_skate_m_per_m}};
}

// The optional "fit" object of a gait: every field present, integers whole, numbers finite.
Expected<GaitFitSummary> ReadSummary(const Reader& r, const json& fj, const std::string& path) {
  GaitFitSummary s;
  const std::pair<const char*, int*> ints[] = {{"first_frame", &s.first_frame},
                                               {"num_frames", &s.num_frames},
                                               {"num_cycles", &s.num_cycles},
                                               {"num_clips", &s.num_clips}};
  for (const auto& [key, out] : ints) {
    GS_TRY(v, r.Field(fj, path, key));
    if (!v->is_number_integer() || v->get<long long>() < 0 || v->get<long long>() > (1LL << 31) - 1) {
      return r.Fail(path + "." + key, "expected a whole number >= 0");
    }
    *out = v->get<int>();
  }
  const std::pair<const char*, double*> reals[] = {{"period_s", &s.period_s},
                                                   {"frequency_hz", &s.frequency_hz},
                                                   {"speed_mps", &s.speed_mps},
                                                   {"variance_explained", &s.variance_explained},
                                                   {"fit_r2", &s.fit_r2},
                                                   {"rms_angle_error_deg", &s.rms_angle_error_deg},
                                                   {"rms_position_error_m", &s.rms_position_error_m},
                                                   {"compression_ratio", &s.compression_ratio},
                                                   {"stance_foot_error_m", &s.stance_foot_error_m},
                                                   {"data_skate_m_per_m", &s.data_skate_m_per_m},
                                                   {"model_skate_m_per_m", &s.model_skate_m_per_m}};
  for (const auto& [key, out] : reals) {
    GS_TRY(v, r.Field(fj, path, key));
    GS_TRY(x, r.Number(*v, path + "." + key));
    *out = x;
  }
  return s;
}

}  // namespace

int GaitSet::Find(std::string_view name) const {
  for (size_t i = 0; i < gaits.size(); ++i) {
    if (gaits[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Status GaitSet::Add(GaitModel gait, std::optional<GaitFitSummary> fit) {
  if (gait.name.empty()) return Error{"a gait needs a name"};
  if (!gait.space) return Error{"gait '" + gait.name + "' has no posture space"};
  if (Find(gait.name) >= 0) return Error{"gait name '" + gait.name + "' is used twice"};
  if (!space) {
    space = gait.space;
  } else if (gait.space != space) {
    std::string why;
    if (!gait.space || !space->CompatibleWith(*gait.space, &why)) {
      return Error{"gait '" + gait.name + "' is on another skeleton or posture space than the set: " + why};
    }
    gait.space = space;
  }
  gaits.push_back(std::move(gait));
  fits.push_back(std::move(fit));
  return Status::Ok();
}

std::string GaitSetToJson(const GaitSet& set) {
  json j;
  j["format"] = kFormat;
  j["version"] = kGaitSetVersion;
  const PostureSpace& space = *set.space;
  json joints = json::array();
  for (const motion::Joint& jt : space.skeleton().joints()) {
    json channels = json::array();
    for (motion::Channel c : jt.channels) channels.push_back(std::string(motion::ChannelName(c)));
    joints.push_back({{"name", jt.name},
                      {"parent", jt.parent},
                      {"end_site", jt.end_site},
                      {"offset", {jt.offset.x(), jt.offset.y(), jt.offset.z()}},
                      {"channels", channels}});
  }
  j["skeleton"] = {{"joints", joints}};
  j["source"] = {{"unit", std::string(motion::LengthUnitName(space.source().unit))},
                 {"up", std::string(motion::UpAxisName(space.source().up))}};
  json refs = json::array();
  for (int i = 0; i < space.skeleton().num_joints(); ++i) {
    const Eigen::Matrix3d& R = space.reference(i);
    refs.push_back({R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)});
  }
  j["posture_space"] = {{"body_root", space.body_root()},
                        {"dimension", space.dimension()},
                        {"references", refs},
                        {"static_values", space.static_values()}};
  json gaits = json::array();
  for (size_t g = 0; g < set.gaits.size(); ++g) {
    const GaitModel& m = set.gaits[g];
    json comps = json::array();
    for (const GaitComponent& c : m.components) {
      comps.push_back({{"direction", Numbers(c.direction)},
                       {"harmonics", c.harmonics},
                       {"amplitude", c.amplitude},
                       {"phase", c.phase}});
    }
    json gj = {{"name", m.name},
               {"frequency_hz", m.frequency_hz},
               {"speed_mps", m.speed_mps},
               {"mean", Numbers(m.mean)},
               {"components", comps}};
    if (set.fits[g]) gj["fit"] = SummaryJson(*set.fits[g]);
    gaits.push_back(gj);
  }
  j["gaits"] = gaits;
  return j.dump(1) + "\n";
}

Expected<GaitSet> GaitSetFromJson(std::string_view text, std::string_view source_name) {
  const Reader r(source_name);
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Error{std::string(source_name) + ": not valid JSON"};
  GS_TRY(format, r.Field(j, "$", "format"));
  if (!format->is_string() || format->get<std::string>() != kFormat) return r.Fail("format", "not a gaitspace gait set");
  GS_TRY(version, r.Field(j, "$", "version"));
  if (!version->is_number_integer() || version->get<int>() != kGaitSetVersion) {
    return r.Fail("version", "version " + version->dump() + " is not the supported " + std::to_string(kGaitSetVersion));
  }

  // Skeleton.
  GS_TRY(skj, r.Field(j, "$", "skeleton"));
  GS_TRY(jointsj, r.Field(*skj, "skeleton", "joints"));
  if (!jointsj->is_array() || jointsj->empty()) return r.Fail("skeleton.joints", "expected a non-empty array");
  std::vector<motion::Joint> joints;
  for (size_t i = 0; i < jointsj->size(); ++i) {
    const std::string path = "skeleton.joints[" + std::to_string(i) + "]";
    const json& jj = (*jointsj)[i];
    motion::Joint jt;
    GS_TRY(name, r.Field(jj, path, "name"));
    GS_TRY(parent, r.Field(jj, path, "parent"));
    GS_TRY(end_site, r.Field(jj, path, "end_site"));
    GS_TRY(offset, r.Field(jj, path, "offset"));
    GS_TRY(channels, r.Field(jj, path, "channels"));
    if (!name->is_string()) return r.Fail(path + ".name", "expected a string");
    if (!parent->is_number_integer()) return r.Fail(path + ".parent", "expected an integer");
    if (!end_site->is_boolean()) return r.Fail(path + ".end_site", "expected true or false");
    if (!channels->is_array()) return r.Fail(path + ".channels", "expected an array");
    jt.name = name->get<std::string>();
    jt.parent = parent->get<int>();
    jt.end_site = end_site->get<bool>();
    GS_TRY(off, r.Numbers(*offset, path + ".offset", 3));
    jt.offset = Eigen::Vector3d(off[0], off[1], off[2]);
    for (size_t k = 0; k < channels->size(); ++k) {
      motion::Channel c;
      const json& cj = (*channels)[k];
      if (!cj.is_string() || !motion::ParseChannelName(cj.get<std::string>(), &c)) {
        return r.Fail(path + ".channels[" + std::to_string(k) + "]", "unknown channel " + cj.dump());
      }
      jt.channels.push_back(c);
    }
    joints.push_back(std::move(jt));
  }
  Expected<motion::Skeleton> skeleton = motion::Skeleton::Create(std::move(joints));
  if (!skeleton) return r.Fail("skeleton", skeleton.error());

  GS_TRY(srcj, r.Field(j, "$", "source"));
  GS_TRY(unitj, r.Field(*srcj, "source", "unit"));
  GS_TRY(upj, r.Field(*srcj, "source", "up"));
  motion::Conventions source;
  if (!unitj->is_string() || !motion::ParseLengthUnit(unitj->get<std::string>(), &source.unit)) {
    return r.Fail("source.unit", "unknown unit " + unitj->dump());
  }
  if (!upj->is_string() || !motion::ParseUpAxis(upj->get<std::string>(), &source.up)) {
    return r.Fail("source.up", "unknown axis " + upj->dump());
  }

  // Posture space.
  GS_TRY(psj, r.Field(j, "$", "posture_space"));
  GS_TRY(rootj, r.Field(*psj, "posture_space", "body_root"));
  GS_TRY(refsj, r.Field(*psj, "posture_space", "references"));
  GS_TRY(staticj, r.Field(*psj, "posture_space", "static_values"));
  GS_TRY(dimj, r.Field(*psj, "posture_space", "dimension"));
  if (!rootj->is_number_integer()) return r.Fail("posture_space.body_root", "expected an integer");
  if (!refsj->is_array() || static_cast<int>(refsj->size()) != skeleton->num_joints()) {
    return r.Fail("posture_space.references", "expected one rotation per joint (" + std::to_string(skeleton->num_joints()) + ")");
  }
  std::vector<Eigen::Matrix3d> refs;
  for (size_t i = 0; i < refsj->size(); ++i) {
    GS_TRY(v, r.Numbers((*refsj)[i], "posture_space.references[" + std::to_string(i) + "]", 9));
    Eigen::Matrix3d R;
    R << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    refs.push_back(R);
  }
  GS_TRY(statics, r.Numbers(*staticj, "posture_space.static_values", skeleton->num_channels()));
  Expected<PostureSpace> space = PostureSpace::FromParts(*skeleton, source, rootj->get<int>(), std::move(refs), statics);
  if (!space) return r.Fail("posture_space", space.error());
  if (!dimj->is_number_integer() || dimj->get<int>() != space->dimension()) {
    return r.Fail("posture_space.dimension", "does not match the skeleton's posture layout (" +
                                                 std::to_string(space->dimension()) + ")");
  }
  const long m = space->dimension();

  GaitSet set;
  set.space = std::make_shared<const PostureSpace>(std::move(space).value());
  GS_TRY(gaitsj, r.Field(j, "$", "gaits"));
  if (!gaitsj->is_array()) return r.Fail("gaits", "expected an array");
  for (size_t g = 0; g < gaitsj->size(); ++g) {
    const std::string path = "gaits[" + std::to_string(g) + "]";
    const json& gj = (*gaitsj)[g];
    GaitModel model;
    model.space = set.space;
    GS_TRY(name, r.Field(gj, path, "name"));
    if (!name->is_string() || name->get<std::string>().empty()) return r.Fail(path + ".name", "expected a non-empty string");
    model.name = name->get<std::string>();
    GS_TRY(freq, r.Field(gj, path, "frequency_hz"));
    GS_TRY(f, r.Number(*freq, path + ".frequency_hz"));
    if (!(f > 0.0)) return r.Fail(path + ".frequency_hz", "must be positive");
    model.frequency_hz = f;
    GS_TRY(speed, r.Field(gj, path, "speed_mps"));
    GS_TRY(v, r.Number(*speed, path + ".speed_mps"));
    model.speed_mps = v;
    GS_TRY(meanj, r.Field(gj, path, "mean"));
    GS_TRY(mean, r.Numbers(*meanj, path + ".mean", m));
    model.mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), m);
    GS_TRY(compsj, r.Field(gj, path, "components"));
    if (!compsj->is_array() || compsj->empty()) return r.Fail(path + ".components", "expected a non-empty array");
    for (size_t k = 0; k < compsj->size(); ++k) {
      const std::string cp = path + ".components[" + std::to_string(k) + "]";
      const json& cj = (*compsj)[k];
      GaitComponent c;
      GS_TRY(dirj, r.Field(cj, cp, "direction"));
      GS_TRY(dir, r.Numbers(*dirj, cp + ".direction", m));
      c.direction = Eigen::Map<const Eigen::VectorXd>(dir.data(), m);
      GS_TRY(harmj, r.Field(cj, cp, "harmonics"));
      if (!harmj->is_array() || harmj->empty()) return r.Fail(cp + ".harmonics", "expected a non-empty array");
      for (size_t h = 0; h < harmj->size(); ++h) {
        const json& hj = (*harmj)[h];
        if (!hj.is_number_integer() || hj.get<int>() < 1 || hj.get<int>() > 64) {
          return r.Fail(cp + ".harmonics[" + std::to_string(h) + "]", "expected a whole number in [1, 64]");
        }
        c.harmonics.push_back(hj.get<int>());
      }
      const long nh = static_cast<long>(c.harmonics.size());
      GS_TRY(ampj, r.Field(cj, cp, "amplitude"));
      GS_TRY(amp, r.Numbers(*ampj, cp + ".amplitude", nh));
      GS_TRY(phj, r.Field(cj, cp, "phase"));
      GS_TRY(ph, r.Numbers(*phj, cp + ".phase", nh));
      c.amplitude = amp;
      c.phase = ph;
      model.components.push_back(std::move(c));
    }
    std::optional<GaitFitSummary> fit;
    if (gj.is_object() && gj.contains("fit")) {
      GS_TRY(summary, ReadSummary(r, gj["fit"], path + ".fit"));
      fit = summary;
    }
    if (Status st = set.Add(std::move(model), fit); !st) return r.Fail(path, st.error());
  }
  if (set.gaits.empty()) return r.Fail("gaits", "the set holds no gait");
  return set;
}

Status WriteGaitSet(const std::string& path, const GaitSet& set) {
  return base::WriteTextFile(path, GaitSetToJson(set));
}

Expected<GaitSet> ReadGaitSet(const std::string& path) {
  Expected<std::string> text = base::ReadTextFile(path, 1LL << 30);
  if (!text) return std::move(text).take_error();
  return GaitSetFromJson(*text, path);
}

}  // namespace gaitspace::gait
