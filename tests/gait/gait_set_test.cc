// GaitSet (gait_set.h): Add's checks (names, skeletons, posture spaces), then the JSON format:
// a round trip, and every kind of bad file, each error naming the file and the field.
#include "gaitspace/gait/gait_set.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walks.h"
#include <nlohmann/json.hpp>

#include "gaitspace/motion/procedural_walker.h"
#include "rerig.h"
#include "test_paths.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

using nlohmann::json;

motion::Motion Walk(const std::string& style, double stature_m = 1.75) {
  return testing::Walk(*motion::WalkStyleByName(style), 4, 30, stature_m);
}

struct Fitted {
  GaitModel model;
  GaitFitSummary summary;
};

Fitted Fit(const motion::Motion& m, const std::string& name, std::shared_ptr<const PostureSpace> space = nullptr) {
  GaitFitOptions o;
  o.name = name;
  o.space = std::move(space);
  Fitted f;
  Expected<GaitModel> g = FitGait(m, o, &f.summary);
  EXPECT_TRUE(g.ok()) << g.error();
  f.model = std::move(g).value();
  return f;
}

// Two walker gaits in one posture space (the second fitted in the first's), fitted once.
const GaitSet& TwoGaits() {
  static const GaitSet* set = [] {
    auto* s = new GaitSet;
    Fitted normal = Fit(Walk("normal"), "normal");
    Fitted brisk = Fit(Walk("brisk"), "brisk", normal.model.space);
    EXPECT_TRUE(s->Add(normal.model, normal.summary).ok());
    EXPECT_TRUE(s->Add(brisk.model).ok());  // no summary for this one
    return s;
  }();
  return *set;
}

// The set's JSON, edited by `edit`, read back; the error message (empty if it loaded).
template <class Edit>
std::string ErrorAfter(Edit edit) {
  json j = json::parse(GaitSetToJson(TwoGaits()));
  edit(j);
  Expected<GaitSet> s = GaitSetFromJson(j.dump(), "set.json");
  if (s.ok()) return "";
  EXPECT_EQ(s.error().rfind("set.json: ", 0), 0u) << s.error();  // names the file first
  return s.error();
}

void ExpectSameGaits(const GaitSet& a, const GaitSet& b) {
  ASSERT_EQ(a.gaits.size(), b.gaits.size());
  std::string why;
  EXPECT_TRUE(a.space->CompatibleWith(*b.space, &why)) << why;
  EXPECT_EQ(a.space->dimension(), b.space->dimension());
  EXPECT_EQ(a.space->body_root(), b.space->body_root());
  EXPECT_EQ(a.space->static_values(), b.space->static_values());
  EXPECT_TRUE(a.space->skeleton().SameAs(b.space->skeleton(), 0.0, &why)) << why;
  EXPECT_EQ(a.space->source().unit, b.space->source().unit);
  EXPECT_EQ(a.space->source().up, b.space->source().up);
  for (size_t g = 0; g < a.gaits.size(); ++g) {
    const GaitModel& x = a.gaits[g];
    const GaitModel& y = b.gaits[g];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(y.space, b.space);
    EXPECT_EQ(x.frequency_hz, y.frequency_hz);
    EXPECT_EQ(x.speed_mps, y.speed_mps);
    const PostureSeries sx = x.Series(), sy = y.Series();
    for (int i = 0; i < 20; ++i) {
      const double phase = i / 20.0;
      EXPECT_LT((sx.Evaluate(phase) - sy.Evaluate(phase)).cwiseAbs().maxCoeff(), 1e-9) << x.name << " " << phase;
    }
  }
}

TEST(GaitSetTest, AddRejectsMissingAndRepeatedNames) {
  const GaitSet& two = TwoGaits();
  GaitSet set;
  GaitModel unnamed = two.gaits[0];
  unnamed.name = "";
  Status s = set.Add(unnamed);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("name")) << s.error();
  ASSERT_TRUE(set.Add(two.gaits[0]).ok());
  Status again = set.Add(two.gaits[0]);
  ASSERT_FALSE(again.ok());
  EXPECT_THAT(again.error(), HasSubstr("'normal'")) << again.error();
  EXPECT_THAT(again.error(), HasSubstr("twice")) << again.error();
  EXPECT_EQ(set.gaits.size(), 1u);
  EXPECT_EQ(set.fits.size(), 1u);
}

TEST(GaitSetTest, AddRejectsGaitsOfAnotherSkeletonOrPostureSpace) {
  const GaitSet& two = TwoGaits();
  GaitSet set;
  ASSERT_TRUE(set.Add(two.gaits[0]).ok());
  {
    // Another body size: every offset differs.
    Fitted small = Fit(Walk("normal", 1.5), "small");
    Status s = set.Add(small.model);
    ASSERT_FALSE(s.ok());
    EXPECT_THAT(s.error(), HasSubstr("'small'")) << s.error();
    EXPECT_THAT(s.error(), HasSubstr("skeleton")) << s.error();
  }
  {
    // Another rig: other joints.
    Fitted rig = Fit(testing::NineteenJointRig(Walk("normal")), "rig");
    Status s = set.Add(rig.model);
    ASSERT_FALSE(s.ok());
    EXPECT_THAT(s.error(), HasSubstr("skeleton")) << s.error();
  }
  {
    // Same skeleton, but fitted in its own posture space (other reference rotations).
    Fitted own = Fit(Walk("slow"), "own");
    Status s = set.Add(own.model);
    ASSERT_FALSE(s.ok());
    EXPECT_THAT(s.error(), HasSubstr("reference rotation")) << s.error();
  }
  {
    GaitModel no_space = two.gaits[1];
    no_space.space = nullptr;
    EXPECT_FALSE(set.Add(no_space).ok());
  }
  EXPECT_EQ(set.gaits.size(), 1u);
  // An equal space rebuilt from its parts is accepted, and the gait then uses the set's.
  const PostureSpace& sp = *two.space;
  std::vector<Eigen::Matrix3d> refs;
  for (int i = 0; i < sp.skeleton().num_joints(); ++i) refs.push_back(sp.reference(i));
  Expected<PostureSpace> copy =
      PostureSpace::FromParts(sp.skeleton(), sp.source(), sp.body_root(), refs, sp.static_values());
  ASSERT_TRUE(copy.ok()) << copy.error();
  GaitModel brisk = two.gaits[1];
  brisk.space = std::make_shared<const PostureSpace>(std::move(copy).value());
  ASSERT_TRUE(set.Add(brisk).ok());
  EXPECT_EQ(set.gaits[1].space, set.space);
  EXPECT_EQ(set.Find("normal"), 0);
  EXPECT_EQ(set.Find("brisk"), 1);
  EXPECT_EQ(set.Find("tired"), -1);
  EXPECT_EQ(set.Find(""), -1);
}

// A gait without any posture space differs from every set, the empty one too (else the set's
// space stays null and GaitSetToJson has nothing to write; fixed in gait_set.cc, commit affa326).
TEST(GaitSetTest, AddRejectsAGaitWithoutAPostureSpaceOnAnEmptySet) {
  GaitModel no_space = TwoGaits().gaits[0];
  no_space.space = nullptr;
  GaitSet set;
  Status s = set.Add(no_space);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("'normal' has no posture space")) << s.error();
  EXPECT_EQ(set.space, nullptr);
  EXPECT_TRUE(set.gaits.empty());
}

TEST(GaitSetTest, JsonRoundTripKeepsEveryGait) {
  const GaitSet& set = TwoGaits();
  const std::string text = GaitSetToJson(set);
  Expected<GaitSet> back = GaitSetFromJson(text, "set.json");
  ASSERT_TRUE(back.ok()) << back.error();
  ExpectSameGaits(set, *back);
  ASSERT_EQ(back->fits.size(), back->gaits.size());
  // The format, its version and the fit summary (names as in `gaitspace fit --json`).
  const json j = json::parse(text);
  EXPECT_EQ(j["format"], "gaitspace-gait-set");
  EXPECT_EQ(j["version"], kGaitSetVersion);
  ASSERT_TRUE(j["gaits"][0].contains("fit"));
  EXPECT_FALSE(j["gaits"][1].contains("fit"));
  for (const char* key : {"period_s", "speed_mps", "variance_explained", "fit_r2", "rms_angle_error_deg",
                          "rms_position_error_m", "compression_ratio", "num_cycles"}) {
    EXPECT_TRUE(j["gaits"][0]["fit"].contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["gaits"][0]["fit"]["period_s"].get<double>(), set.fits[0]->period_s);
  // The summaries are read back (the Fourier report is not stored).
  ASSERT_TRUE(back->fits[0].has_value());
  EXPECT_FALSE(back->fits[1].has_value());
  const GaitFitSummary& a = *set.fits[0];
  const GaitFitSummary& b = *back->fits[0];
  EXPECT_EQ(b.first_frame, a.first_frame);
  EXPECT_EQ(b.num_frames, a.num_frames);
  EXPECT_EQ(b.num_cycles, a.num_cycles);
  EXPECT_EQ(b.num_clips, a.num_clips);
  EXPECT_EQ(b.period_s, a.period_s);
  EXPECT_EQ(b.speed_mps, a.speed_mps);
  EXPECT_EQ(b.fit_r2, a.fit_r2);
  EXPECT_EQ(b.rms_position_error_m, a.rms_position_error_m);
  EXPECT_EQ(b.compression_ratio, a.compression_ratio);
  // Writing what was read gives the same models again.
  Expected<GaitSet> twice = GaitSetFromJson(GaitSetToJson(*back), "again.json");
  ASSERT_TRUE(twice.ok()) << twice.error();
  ExpectSameGaits(*back, *twice);
}

TEST(GaitSetTest, FileRoundTripAndMissingFile) {
  const std::string path = (std::filesystem::path(testing::TempDir()) / "gait_set_test.json").string();
  ASSERT_TRUE(WriteGaitSet(path, TwoGaits()).ok());
  Expected<GaitSet> back = ReadGaitSet(path);
  ASSERT_TRUE(back.ok()) << back.error();
  ExpectSameGaits(TwoGaits(), *back);
  const std::string missing = (std::filesystem::path(testing::TempDir()) / "no_such_set.json").string();
  Expected<GaitSet> none = ReadGaitSet(missing);
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error(), HasSubstr(missing)) << none.error();
  // Errors in a file name the file.
  const std::string bad = (std::filesystem::path(testing::TempDir()) / "bad_set.json").string();
  std::ofstream(bad) << "{\"format\": \"gaitspace-gait-set\", \"version\": 7}";
  Expected<GaitSet> wrong = ReadGaitSet(bad);
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().rfind(bad + ": version", 0), 0u) << wrong.error();
}

TEST(GaitSetTest, RejectsTextThatIsNotJson) {
  for (const char* text : {"", "{", "[1, 2", "gaits: []", "{\"format\": nan}"}) {
    Expected<GaitSet> s = GaitSetFromJson(text, "set.json");
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_EQ(s.error(), "set.json: not valid JSON") << text;
  }
  Expected<GaitSet> array = GaitSetFromJson("[]", "set.json");
  ASSERT_FALSE(array.ok());
  EXPECT_THAT(array.error(), HasSubstr("expected an object")) << array.error();
}

TEST(GaitSetTest, RejectsAnotherFormatOrVersion) {
  EXPECT_THAT(ErrorAfter([](json& j) { j.erase("format"); }), HasSubstr("format: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) { j["format"] = "bvh"; }), HasSubstr("not a gaitspace gait set"));
  for (json version : {json(kGaitSetVersion + 1), json(0), json("1"), json(1.5), json(nullptr)}) {
    const std::string e = ErrorAfter([&](json& j) { j["version"] = version; });
    EXPECT_THAT(e, HasSubstr("set.json: version:")) << version.dump() << ": " << e;
    EXPECT_THAT(e, HasSubstr("supported " + std::to_string(kGaitSetVersion))) << e;
  }
  EXPECT_THAT(ErrorAfter([](json& j) { j.erase("version"); }), HasSubstr("version: missing"));
}

TEST(GaitSetTest, BadFitSummaryFieldsNameTheField) {
  EXPECT_THAT(ErrorAfter([](json& j) { j["gaits"][0]["fit"].erase("fit_r2"); }), HasSubstr("gaits[0].fit.fit_r2: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) { j["gaits"][0]["fit"]["num_cycles"] = 2.5; }), HasSubstr("gaits[0].fit.num_cycles: expected a whole number"));
  EXPECT_THAT(ErrorAfter([](json& j) { j["gaits"][0]["fit"]["speed_mps"] = "fast"; }), HasSubstr("gaits[0].fit.speed_mps: expected a number"));
  EXPECT_THAT(ErrorAfter([](json& j) { j["gaits"][0]["fit"] = 3; }), HasSubstr("gaits[0].fit: expected an object"));
}

TEST(GaitSetTest, WrongSizesNameTheField) {
  const int m = TwoGaits().space->dimension();
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["mean"].erase(0); });
    EXPECT_THAT(e, HasSubstr("gaits[0].mean: expected " + std::to_string(m) + " numbers, found " + std::to_string(m - 1)))
        << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][1]["components"][2]["direction"].push_back(0.0); });
    EXPECT_THAT(e, HasSubstr("gaits[1].components[2].direction: expected " + std::to_string(m) + " numbers, found " +
                     std::to_string(m + 1)))
        << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["components"][1]["amplitude"].push_back(0.1); });
    EXPECT_THAT(e, HasSubstr("gaits[0].components[1].amplitude: expected 1 numbers, found 2")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["components"][3]["phase"] = json::array(); });
    EXPECT_THAT(e, HasSubstr("gaits[0].components[3].phase: expected 1 numbers, found 0")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["skeleton"]["joints"][2]["offset"].erase(1); });
    EXPECT_THAT(e, HasSubstr("skeleton.joints[2].offset: expected 3 numbers")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["posture_space"]["references"].erase(0); });
    EXPECT_THAT(e, HasSubstr("posture_space.references: expected one rotation per joint")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["posture_space"]["references"][4].erase(8); });
    EXPECT_THAT(e, HasSubstr("posture_space.references[4]: expected 9 numbers, found 8")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["posture_space"]["static_values"].push_back(1.0); });
    EXPECT_THAT(e, HasSubstr("posture_space.static_values: expected")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["posture_space"]["dimension"] = 65; });
    EXPECT_THAT(e, HasSubstr("posture_space.dimension: does not match")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["components"] = json::array(); });
    EXPECT_THAT(e, HasSubstr("gaits[0].components: expected a non-empty array")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"] = json::array(); });
    EXPECT_THAT(e, HasSubstr("gaits: the set holds no gait")) << e;
  }
}

TEST(GaitSetTest, NonFiniteAndNonNumberFieldsNameTheField) {
  {
    // NaN cannot be written in JSON: nlohmann writes it as null.
    const std::string e =
        ErrorAfter([](json& j) { j["gaits"][0]["speed_mps"] = std::numeric_limits<double>::quiet_NaN(); });
    EXPECT_THAT(e, HasSubstr("gaits[0].speed_mps: expected a number")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["mean"][3] = "x"; });
    EXPECT_THAT(e, HasSubstr("gaits[0].mean[3]: expected a number")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][1]["components"][0]["direction"][5] = nullptr; });
    EXPECT_THAT(e, HasSubstr("gaits[1].components[0].direction[5]: expected a number")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["mean"] = 2.0; });
    EXPECT_THAT(e, HasSubstr("gaits[0].mean: expected an array of numbers")) << e;
  }
  {
    // A number too large for a double: the JSON parser rejects it (so the reader's own
    // finiteness check only guards values built in memory).
    std::string text = GaitSetToJson(TwoGaits());
    json j = json::parse(text);
    j["gaits"][0]["frequency_hz"] = 123456.0;
    text = j.dump();
    const size_t at = text.find("123456.0");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 8, "1e999");
    Expected<GaitSet> s = GaitSetFromJson(text, "set.json");
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error(), "set.json: not valid JSON");
  }
  for (double f : {0.0, -1.0}) {
    const std::string e = ErrorAfter([&](json& j) { j["gaits"][0]["frequency_hz"] = f; });
    EXPECT_THAT(e, HasSubstr("gaits[0].frequency_hz: must be positive")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["components"][0]["harmonics"][0] = 0; });
    EXPECT_THAT(e, HasSubstr("gaits[0].components[0].harmonics[0]: expected a whole number in [1, 64]"))
        << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["components"][0]["harmonics"][0] = 1.5; });
    EXPECT_THAT(e, HasSubstr("gaits[0].components[0].harmonics[0]")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["posture_space"]["body_root"] = "Hips"; });
    EXPECT_THAT(e, HasSubstr("posture_space.body_root: expected an integer")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) {
      j["posture_space"]["references"][5] = json::array({2, 0, 0, 0, 2, 0, 0, 0, 2});
    });
    EXPECT_THAT(e, HasSubstr("posture_space: ")) << e;
    EXPECT_THAT(e, HasSubstr("not a rotation")) << e;
  }
}

TEST(GaitSetTest, MissingFieldsNameTheirPath) {
  EXPECT_THAT(ErrorAfter([](json& j) { j["gaits"][0].erase("speed_mps"); }), HasSubstr("gaits[0].speed_mps: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) { j["gaits"][1].erase("name"); }), HasSubstr("gaits[1].name: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) {
              j["gaits"][0]["components"][2].erase("harmonics");
            }), HasSubstr("gaits[0].components[2].harmonics: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) { j["posture_space"].erase("references"); }), HasSubstr("posture_space.references: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) {
              j["skeleton"]["joints"][3].erase("offset");
            }), HasSubstr("skeleton.joints[3].offset: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) { j.erase("skeleton"); }), HasSubstr("skeleton: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) { j.erase("gaits"); }), HasSubstr("gaits: missing"));
  EXPECT_THAT(ErrorAfter([](json& j) { j["source"].erase("up"); }), HasSubstr("source.up: missing"));
}

TEST(GaitSetTest, RejectsBadNamesSkeletonsAndConventions) {
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][1]["name"] = j["gaits"][0]["name"]; });
    EXPECT_THAT(e, HasSubstr("gaits[1]: ")) << e;
    EXPECT_THAT(e, HasSubstr("'normal' is used twice")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["gaits"][0]["name"] = ""; });
    EXPECT_THAT(e, HasSubstr("gaits[0].name: expected a non-empty string")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["skeleton"]["joints"][1]["channels"][0] = "Wrotation"; });
    EXPECT_THAT(e, HasSubstr("skeleton.joints[1].channels[0]: unknown channel")) << e;
  }
  {
    // A parent after its child: the skeleton itself is invalid.
    const std::string e = ErrorAfter([](json& j) { j["skeleton"]["joints"][1]["parent"] = 5; });
    EXPECT_THAT(e, HasSubstr("set.json: skeleton: ")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["skeleton"]["joints"] = json::array(); });
    EXPECT_THAT(e, HasSubstr("skeleton.joints: expected a non-empty array")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["source"]["unit"] = "furlong"; });
    EXPECT_THAT(e, HasSubstr("source.unit: unknown unit")) << e;
  }
  {
    const std::string e = ErrorAfter([](json& j) { j["source"]["up"] = "x"; });
    EXPECT_THAT(e, HasSubstr("source.up: unknown axis")) << e;
  }
  {
    // The body root must carry 3 position and 3 rotation channels.
    const std::string e = ErrorAfter([](json& j) { j["posture_space"]["body_root"] = 1; });
    EXPECT_THAT(e, HasSubstr("posture_space: ")) << e;
  }
  // And an untouched file loads.
  EXPECT_EQ(ErrorAfter([](json&) {}), "");
}

}  // namespace
}  // namespace gaitspace::gait
