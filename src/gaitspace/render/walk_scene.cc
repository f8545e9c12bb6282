#include "gaitspace/render/walk_scene.h"

#include <algorithm>
#include <cmath>

#include "gaitspace/physics/support_polygon.h"
#include "gaitspace/physics/zero_moment_point.h"

namespace gaitspace::render {

namespace {

constexpr float kPhysicsTint[4] = {0.35f, 0.55f, 0.85f, 1.0f};
constexpr float kComColor[4] = {0.9f, 0.1f, 0.1f, 1.0f};
constexpr float kSupportColor[4] = {0.1f, 0.75f, 0.2f, 1.0f};
constexpr float kZmpColor[4] = {1.0f, 0.55f, 0.0f, 1.0f};
constexpr double kOverlayLift = 0.003;  // m above the floor: no z-fighting with the plane

int RootBody(const mjModel* m) { return m->njnt > 0 ? m->jnt_bodyid[0] : 1; }

}  // namespace

physics::MjModelPtr MakeDisplayModel(const mjModel* m, int width, int height) {
  physics::MjModelPtr copy(mj_copyModel(nullptr, m));
  if (!copy) return copy;
  copy->vis.global.offwidth = width;
  copy->vis.global.offheight = height;
  copy->vis.map.force = 0.001f;
  copy->vis.scale.forcewidth = 0.03f;
  copy->vis.map.haze = 0.3f;
  copy->vis.quality.shadowsize = 2048;
  return copy;
}

void FitDisplayToCrowd(mjModel* display, double extent_m) {
  const int floor = mj_name2id(display, mjOBJ_GEOM, "floor");
  if (floor >= 0) {
    display->geom_size[3 * floor + 0] = std::max<mjtNum>(display->geom_size[3 * floor + 0], 1000.0);
    display->geom_size[3 * floor + 1] = std::max<mjtNum>(display->geom_size[3 * floor + 1], 1000.0);
  }
  // mjv_updateScene's far plane is zfar x the model's extent; the camera stands 3 + 0.9 extent
  // back (SetCrowdView) and the block reaches another extent behind its middle.
  const double far_m = 3.0 + 2.0 * extent_m + 50.0;
  if (display->stat.extent > 0) {
    display->vis.map.zfar = std::max(display->vis.map.zfar, static_cast<float>(far_m / display->stat.extent));
  }
}

WalkScene::WalkScene(const mjModel* m, int max_geoms) {
  mjv_defaultScene(&scene_);
  mjv_makeScene(m, &scene_, max_geoms);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  mjv_defaultPerturb(&perturb_);
  camera_.type = mjCAMERA_FREE;
  SetSideView(false);
}

void WalkScene::SetSideView(bool two_figures) {
  camera_.azimuth = two_figures ? 125 : 90;  // 90: looking along +Y, the walk (+X) goes left to right
  camera_.elevation = two_figures ? -18 : -12;
  camera_.distance = two_figures ? 4.5 : 4.0;
}

void WalkScene::SetCrowdView(double extent_m) {
  camera_.azimuth = 135;
  camera_.elevation = -28;
  camera_.distance = 3.0 + 0.9 * extent_m;
}

WalkScene::~WalkScene() { mjv_freeScene(&scene_); }

mjvGeom* WalkScene::NewGeom() {
  if (scene_.ngeom >= scene_.maxgeom) return nullptr;
  return &scene_.geoms[scene_.ngeom++];
}

void WalkScene::Update(const mjModel* m, const physics::Humanoid& humanoid, std::span<const Figure> figures,
                       const OverlayOptions& overlays, const Eigen::Vector3d& look_at) {
  option_.flags[mjVIS_CONTACTFORCE] = overlays.contact_forces ? 1 : 0;
  for (int i = 0; i < 3; ++i) camera_.lookat[i] = look_at[i];
  if (figures.empty()) return;
  mjv_updateScene(m, figures[0].d, &option_, &perturb_, &camera_, mjCAT_ALL, &scene_);
  for (size_t f = 0; f < figures.size(); ++f) {
    const int first = f == 0 ? 0 : scene_.ngeom;
    if (f > 0) mjv_addGeoms(m, figures[f].d, &option_, &perturb_, mjCAT_DYNAMIC | mjCAT_DECOR, &scene_);
    if (figures[f].tinted) {
      for (int g = first; g < scene_.ngeom; ++g) {
        mjvGeom& geom = scene_.geoms[g];
        if (geom.category != mjCAT_DYNAMIC) continue;
        for (int c = 0; c < 3; ++c) geom.rgba[c] = kPhysicsTint[c];
      }
    }
    AddOverlays(m, humanoid, figures[f], overlays);
  }
}

void WalkScene::AddOverlays(const mjModel* m, const physics::Humanoid& humanoid, const Figure& figure,
                            const OverlayOptions& o) {
  const mjData* d = figure.d;
  const double floor_z = humanoid.floor_height_m + kOverlayLift;
  if (o.com) {
    const mjtNum* com = d->subtree_com + 3 * RootBody(m);
    const mjtNum size[3] = {0.04, 0, 0};
    if (mjvGeom* g = NewGeom()) {
      mjv_initGeom(g, mjGEOM_SPHERE, size, com, nullptr, kComColor);
      g->category = mjCAT_DECOR;
    }
    if (mjvGeom* g = NewGeom()) {
      mjv_initGeom(g, mjGEOM_CAPSULE, size, com, nullptr, kComColor);
      mjv_makeConnector(g, mjGEOM_CAPSULE, 0.006, com[0], com[1], com[2], com[0], com[1], floor_z);
      g->category = mjCAT_DECOR;
    }
  }
  if (o.support_polygon) {
    const std::vector<Eigen::Vector2d> hull = physics::SupportPolygon(humanoid, d);
    const size_t n = hull.size();
    for (size_t i = 0; i < n && n >= 2; ++i) {
      const Eigen::Vector2d& a = hull[i];
      const Eigen::Vector2d& b = hull[(i + 1) % n];
      if (n == 2 && i == 1) break;  // a segment, not a loop
      mjvGeom* g = NewGeom();
      if (!g) break;
      const mjtNum size[3] = {0.008, 0, 0};
      mjv_initGeom(g, mjGEOM_CAPSULE, size, nullptr, nullptr, kSupportColor);
      mjv_makeConnector(g, mjGEOM_CAPSULE, 0.008, a.x(), a.y(), floor_z, b.x(), b.y(), floor_z);
      g->category = mjCAT_DECOR;
    }
  }
  if (o.zmp) {
    // Last: the dynamic ZMP runs mj_kinematics again on the reference state, which is unchanged.
    const std::optional<Eigen::Vector2d> zmp = figure.simulated ? physics::ContactCentreOfPressure(m, figure.d)
                                                                : physics::DynamicZmp(m, figure.d, humanoid.floor_height_m);
    if (zmp && zmp->allFinite()) {
      if (mjvGeom* g = NewGeom()) {
        const mjtNum size[3] = {0.035, 0.035, 0.002};
        const mjtNum pos[3] = {zmp->x(), zmp->y(), floor_z + 0.002};
        mjv_initGeom(g, mjGEOM_CYLINDER, size, pos, nullptr, kZmpColor);
        g->category = mjCAT_DECOR;
      }
    }
  }
}

Eigen::Vector3d FollowPoint(const physics::Humanoid& humanoid, std::span<const Figure> figures) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const Figure& f : figures) p += Eigen::Map<const Eigen::Vector3d>(f.d->qpos);
  if (!figures.empty()) p /= static_cast<double>(figures.size());
  p.z() = humanoid.floor_height_m + 0.9;
  return p;
}

}  // namespace gaitspace::render
