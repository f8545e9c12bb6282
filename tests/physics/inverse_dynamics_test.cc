// inverse_dynamics.h on cases with known answers: a static standing body (contacts carry its
// weight, no residual), the same body accelerating upwards (contacts carry m (g + a)), held
// off the floor (one body weight of residual) and dragged faster than a contact may slide;
// and damping or armature in the model do not count as physics.
#include "gaitspace/physics/inverse_dynamics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "physics_fixtures.h"
#include "walks.h"

namespace gaitspace::physics {
namespace {

using ::testing::HasSubstr;

using testing::BuildOrDie;
using testing::HeldReference;
using testing::StandingWalker;

double Weight(const Humanoid& h, const mjModel* m) { return h.total_mass_kg * std::abs(m->opt.gravity[2]); }

TEST(InverseDynamicsTest, OptionsNameTheBadField) {
  const std::pair<const char*, InverseDynamicsOptions> bad[] = {
      {"contact_band_m", [] { InverseDynamicsOptions o; o.contact_band_m = 0; return o; }()},
      {"max_slide_mps", [] { InverseDynamicsOptions o; o.max_slide_mps = -1; return o; }()},
      {"slip_allowance_m", [] { InverseDynamicsOptions o; o.slip_allowance_m = 0.5; return o; }()},
      {"friction", [] { InverseDynamicsOptions o; o.friction = std::nan(""); return o; }()},
      {"pyramid_edges", [] { InverseDynamicsOptions o; o.pyramid_edges = 5; return o; }()},
      {"frame_stride", [] { InverseDynamicsOptions o; o.frame_stride = 0; return o; }()},
      {"slide_cost_s_per_m", [] { InverseDynamicsOptions o; o.slide_cost_s_per_m = -0.1; return o; }()},
  };
  for (const auto& [field, o] : bad) {
    std::string e;
    EXPECT_FALSE(o.IsValid(&e)) << field;
    EXPECT_THAT(e, HasSubstr(field)) << e;
  }
  EXPECT_TRUE(InverseDynamicsOptions().IsValid(nullptr));
}

TEST(InverseDynamicsTest, StandingStillTheFeetCarryTheWeight) {
  const motion::Motion stand = StandingWalker();
  testing::Built b = BuildOrDie(stand);
  const Reference r = HeldReference(b.humanoid, b.model.get(), stand, 0.2);
  Expected<InverseDynamicsResult> id = InverseDynamics(b.humanoid, b.model.get(), r);
  ASSERT_TRUE(id.ok()) << id.error();
  EXPECT_LT(*id->metrics.Get("id_residual_mean_bw"), 1e-6);
  EXPECT_LT(*id->metrics.Get("id_residual_p95_bw"), 1e-6);
  const double w = Weight(b.humanoid, b.model.get());
  for (const InverseDynamicsFrame& f : id->frames) {
    EXPECT_EQ(f.contacts, 8);  // every corner of both feet's sole box (toes that never bend: a rigid foot)
    EXPECT_NEAR(f.contact_force.z(), w, 1e-6 * w);
    EXPECT_NEAR(f.contact_force.head<2>().norm(), 0.0, 1e-6 * w);
  }
}

// Accelerating upwards at 2 m/s^2 while standing: the contacts push m (g + 2).
TEST(InverseDynamicsTest, AcceleratingUpTheFeetPushHarder) {
  const motion::Motion stand = StandingWalker();
  testing::Built b = BuildOrDie(stand);
  Reference r = HeldReference(b.humanoid, b.model.get(), stand, 0.1);
  r.qacc.row(2).setConstant(2.0);
  Expected<InverseDynamicsResult> id = InverseDynamics(b.humanoid, b.model.get(), r);
  ASSERT_TRUE(id.ok()) << id.error();
  EXPECT_LT(*id->metrics.Get("id_residual_mean_bw"), 1e-6);
  const double up = b.humanoid.total_mass_kg * (std::abs(b.model->opt.gravity[2]) + 2.0);
  for (const InverseDynamicsFrame& f : id->frames) EXPECT_NEAR(f.contact_force.z(), up, 1e-6 * up);
}

// Off the floor nothing can push: the residual is exactly the weight.
TEST(InverseDynamicsTest, ABodyHeldOffTheFloorNeedsOneBodyWeight) {
  const motion::Motion stand = StandingWalker();
  testing::Built b = BuildOrDie(stand);
  Reference r = HeldReference(b.humanoid, b.model.get(), stand, 0.2);
  r.qpos.row(2).array() += 0.05;
  Expected<InverseDynamicsResult> id = InverseDynamics(b.humanoid, b.model.get(), r);
  ASSERT_TRUE(id.ok()) << id.error();
  EXPECT_NEAR(*id->metrics.Get("id_residual_mean_bw"), 1.0, 1e-9);
  EXPECT_NEAR(*id->metrics.Get("id_residual_p95_bw"), 1.0, 1e-9);
  for (const InverseDynamicsFrame& f : id->frames) EXPECT_EQ(f.contacts, 0);
}

// Sliding slower than max_slide_mps the feet stick and push as they need. Faster, they slide:
// with kinetic friction 0 they carry nothing (the whole weight is residual); with mu_k they can
// push only along n - mu_k v_hat, so they hold the weight up only while braking the slide, and
// the best they do leaves sin(atan mu_k) of it (the missing push along the slide) as residual.
TEST(InverseDynamicsTest, SlidingFeetPushOnlyAgainstTheirSlide) {
  const motion::Motion stand = StandingWalker();
  testing::Built b = BuildOrDie(stand);
  InverseDynamicsOptions o;
  o.slide_cost_s_per_m = 0;  // Coulomb's answers exactly: no price on loading a moving point
  const Reference slow = HeldReference(b.humanoid, b.model.get(), stand, 0.2, Eigen::Vector3d(0.5 * o.max_slide_mps, 0, 0));
  Expected<InverseDynamicsResult> stick = InverseDynamics(b.humanoid, b.model.get(), slow, o);
  ASSERT_TRUE(stick.ok()) << stick.error();
  EXPECT_NEAR(*stick->metrics.Get("id_residual_mean_bw"), 0.0, 1e-6);
  for (const InverseDynamicsFrame& f : stick->frames) EXPECT_EQ(f.sliding, 0);
  for (const double direction : {1.0, -1.0}) {
    const Reference fast =
        HeldReference(b.humanoid, b.model.get(), stand, 0.2, Eigen::Vector3d(direction * 2.0 * o.max_slide_mps, 0, 0));
    InverseDynamicsOptions frictionless = o;
    frictionless.kinetic_friction = 0;
    Expected<InverseDynamicsResult> none = InverseDynamics(b.humanoid, b.model.get(), fast, frictionless);
    ASSERT_TRUE(none.ok()) << none.error();
    EXPECT_NEAR(*none->metrics.Get("id_residual_mean_bw"), 1.0, 1e-6);
    Expected<InverseDynamicsResult> slide = InverseDynamics(b.humanoid, b.model.get(), fast, o);
    ASSERT_TRUE(slide.ok()) << slide.error();
    const double best = std::sin(std::atan(o.kinetic_friction));  // 0.51 for mu_k 0.6
    EXPECT_GE(*slide->metrics.Get("id_residual_mean_bw"), best - 1e-6);
    EXPECT_LT(*slide->metrics.Get("id_residual_mean_bw"), best + 0.05);
    const double weight = b.humanoid.total_mass_kg * std::abs(b.model->opt.gravity[2]);
    for (const InverseDynamicsFrame& f : slide->frames) {
      EXPECT_GT(f.sliding, 0);
      EXPECT_EQ(f.sliding, f.contacts);
      // The residual pushes along the slide (friction brakes it); the floor holds most of the
      // weight (force alone: 1 / (1 + mu_k^2) = 0.74 of it; the moment rows share the fit).
      EXPECT_GT(direction * f.residual_force.x(), 0.3 * weight);
      EXPECT_GT(f.contact_force.z(), 0.5 * weight);
      EXPECT_LT(direction * f.contact_force.x(), -0.2 * weight);
    }
  }
}

// The loaded slide is how far the body's weight slides per metre walked: 0 standing, ~1 when
// both feet slide with the body (101 frames of 0.002 s over 0.2 s: 1.01). The slide price
// changes neither where no other contact can carry the load. Where one foot's points move and
// the other's stand, it loads the points that move least among the forces that still balance
// the body (the centre of mass is between the feet, so the moving foot keeps part of the load):
// measured 0.50 -> 0.37, the residual unchanged (< 1e-6 bw).
TEST(InverseDynamicsTest, LoadedSlideIsHowFarTheWeightSlides) {
  const motion::Motion stand = StandingWalker();
  testing::Built b = BuildOrDie(stand);
  InverseDynamicsOptions unpriced;
  unpriced.slide_cost_s_per_m = 0;
  const Reference still = HeldReference(b.humanoid, b.model.get(), stand, 0.2);
  const Reference sliding = HeldReference(b.humanoid, b.model.get(), stand, 0.2, Eigen::Vector3d(0.1, 0, 0));
  for (const InverseDynamicsOptions& o : {InverseDynamicsOptions(), unpriced}) {
    Expected<InverseDynamicsResult> a = InverseDynamics(b.humanoid, b.model.get(), still, o);
    Expected<InverseDynamicsResult> s = InverseDynamics(b.humanoid, b.model.get(), sliding, o);
    ASSERT_TRUE(a.ok() && s.ok());
    EXPECT_EQ(*a->metrics.Get("id_loaded_slide_m_per_m"), 0.0);
    EXPECT_NEAR(*s->metrics.Get("id_loaded_slide_m_per_m"), 1.01, 0.01);
    EXPECT_LT(*s->metrics.Get("id_residual_mean_bw"), 1e-4);
  }
  // The left ankle turns (velocity only, the pose held): its sole points move, the right's do not.
  Reference one = still;
  const int ankle = b.model->body_dofadr[b.humanoid.soles[0].front().body_id];
  ASSERT_GE(ankle, 6);
  one.qvel.row(ankle).setConstant(1.0);
  Expected<InverseDynamicsResult> free_choice = InverseDynamics(b.humanoid, b.model.get(), one, unpriced);
  Expected<InverseDynamicsResult> priced = InverseDynamics(b.humanoid, b.model.get(), one);
  ASSERT_TRUE(free_choice.ok() && priced.ok());
  const double before = *free_choice->metrics.Get("id_loaded_slide_m_per_m");
  const double after = *priced->metrics.Get("id_loaded_slide_m_per_m");
  std::printf("[ measured ] one foot moving: loaded slide %.4f unpriced, %.4f priced; residual %.2g -> %.2g bw\n", before,
              after, *free_choice->metrics.Get("id_residual_mean_bw"), *priced->metrics.Get("id_residual_mean_bw"));
  EXPECT_GT(before, 0.0);
  EXPECT_LT(after, 0.85 * before);
  EXPECT_LT(*priced->metrics.Get("id_residual_mean_bw"), *free_choice->metrics.Get("id_residual_mean_bw") + 1e-5);
}

// A standing body that slips `distance` forwards and stops: accelerating at `a` to a peak speed
// of sqrt(a distance), then braking at `a` (rest before and after).
Reference Slip(const testing::Built& b, const motion::Motion& stand, double distance, double a) {
  Reference r = HeldReference(b.humanoid, b.model.get(), stand, 0.5);
  const double half = std::sqrt(distance / a), start = 0.1;
  for (int t = 0; t < r.num_frames; ++t) {
    const double s = std::clamp(t * r.dt_s - start, 0.0, 2 * half);
    const double x = s < half ? 0.5 * a * s * s : distance - 0.5 * a * (2 * half - s) * (2 * half - s);
    const double v = s < half ? a * s : a * (2 * half - s);
    const bool moving = s > 0 && s < 2 * half;
    r.qpos(0, t) += x;
    r.qvel(0, t) = v;
    r.qacc(0, t) = moving ? (s < half ? a : -a) : 0.0;
  }
  return r;
}

// A contact that slips a little and stops (a heel settling after heel strike, marker noise)
// holds static friction even where its speed passes max_slide_mps; with the allowance off the
// same slip slides. A slip of three allowances at the same acceleration leaves its plant (the
// slowest frame, the first of equals: the rest before it) and slides where it is fast. Judged by which points slide, not by the residual: the
// body slips as a whole, so its centre of pressure would have to be ~0.5 m ahead of its feet,
// and the force part of the wrench fit is not monotone in the columns it is given.
TEST(InverseDynamicsTest, ASlipWithinTheAllowanceSticksALongerOneSlides) {
  const motion::Motion stand = StandingWalker();
  testing::Built b = BuildOrDie(stand);
  InverseDynamicsOptions o;
  const double a = 6.0;  // m/s^2, within friction 1
  const double short_slip = 0.75 * o.slip_allowance_m;
  ASSERT_GT(std::sqrt(a * short_slip), 1.1 * o.max_slide_mps);  // the peak speed is a slide's
  auto sliding_frames = [](const InverseDynamicsResult& r) {
    int n = 0;
    for (const InverseDynamicsFrame& f : r.frames) n += f.sliding > 0;
    return n;
  };
  const Reference settle = Slip(b, stand, short_slip, a);
  Expected<InverseDynamicsResult> held = InverseDynamics(b.humanoid, b.model.get(), settle, o);
  ASSERT_TRUE(held.ok()) << held.error();
  EXPECT_EQ(sliding_frames(*held), 0);

  InverseDynamicsOptions off = o;
  off.slip_allowance_m = 0;
  Expected<InverseDynamicsResult> unheld = InverseDynamics(b.humanoid, b.model.get(), settle, off);
  ASSERT_TRUE(unheld.ok()) << unheld.error();
  EXPECT_GT(sliding_frames(*unheld), 5);

  const Reference skid = Slip(b, stand, 3 * o.slip_allowance_m, a);
  Expected<InverseDynamicsResult> slid = InverseDynamics(b.humanoid, b.model.get(), skid, o);
  ASSERT_TRUE(slid.ok()) << slid.error();
  // Beyond the allowance from the start and faster than max_slide_mps: from 0.082 s into the
  // slip (x = 2 cm) to 0.158 s (braking through 0.25 m/s), 38 frames at 2 ms.
  EXPECT_GE(sliding_frames(*slid), 35);
  EXPECT_LE(sliding_frames(*slid), 41);
}

// DESIGN §4: controller damping and armature are not physics. A walking reference judged on
// a model with both gives the same metrics as on a model without.
TEST(InverseDynamicsTest, DampingAndArmatureDoNotCount) {
  const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 4, 30);
  testing::Built plain = BuildOrDie(walk);
  HumanoidOptions heavy;
  heavy.damping = 50;
  heavy.armature = 0.5;
  testing::Built damped = BuildOrDie(walk, heavy);
  ReferenceOptions ro;
  ro.dt_s = 0.004;
  ro.cycles = 2;
  Expected<Reference> r = ReferenceFromClip(plain.humanoid, plain.model.get(), walk, ro);
  ASSERT_TRUE(r.ok()) << r.error();
  Expected<InverseDynamicsResult> a = InverseDynamics(plain.humanoid, plain.model.get(), *r);
  Expected<InverseDynamicsResult> c = InverseDynamics(damped.humanoid, damped.model.get(), *r);
  ASSERT_TRUE(a.ok() && c.ok());
  for (const auto& [name, value] : a->metrics.Values()) {
    EXPECT_NEAR(*c->metrics.Get(name), value, 1e-9 * std::max(1.0, std::abs(value))) << name;
  }
  // The walker is a plausible walk: contacts explain its root motion.
  EXPECT_LT(*a->metrics.Get("id_residual_mean_bw"), 0.1);
}

TEST(InverseDynamicsTest, RejectsAReferenceOfAnotherModel) {
  const motion::Motion stand = StandingWalker();
  testing::Built b = BuildOrDie(stand);
  Reference r = HeldReference(b.humanoid, b.model.get(), stand, 0.1);
  r.qpos.conservativeResize(r.qpos.rows() - 1, Eigen::NoChange);
  Expected<InverseDynamicsResult> id = InverseDynamics(b.humanoid, b.model.get(), r);
  ASSERT_FALSE(id.ok());
  EXPECT_THAT(id.error(), HasSubstr("does not belong")) << id.error();
}

}  // namespace
}  // namespace gaitspace::physics
