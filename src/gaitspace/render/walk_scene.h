// WalkScene: MuJoCo's abstract scene (mjvScene) of one or two humanoid figures with the
// overlays of the viewer and the renderer, and a camera that follows the walker.
//
// Figure 0 brings the model's static world (floor plane, light) and its own geoms; further
// figures (e.g. the physics twin of "both" mode, moved sideways in its qpos) add their bodies
// and decorations only, tinted so the two can be told apart. Overlays are extra scene geoms:
// the whole-body centre of mass (d->subtree_com of the root body) as a sphere with a line down
// to the floor, the support polygon (support_polygon.h) as a loop of thin capsules just above
// the floor, the zero-moment point (zero_moment_point.h) as a flat orange disk on the floor
// (none while nothing pushes), and MuJoCo's own contact-force arrows (mjVIS_CONTACTFORCE: only states from
// mj_forward have contacts, i.e. physics frames). Building the scene needs no OpenGL context;
// drawing it is SceneRenderer's job (scene_renderer.h).
#pragma once

#include <span>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "gaitspace/physics/humanoid.h"

namespace gaitspace::render {

struct OverlayOptions {
  bool com = true;
  bool support_polygon = true;
  bool contact_forces = true;
  bool zmp = true;
};

inline constexpr double kBothOffsetM = 0.5;  // each figure's sideways shift when two are shown

struct Figure {
  mjData* d = nullptr;     // kinematics (and, for contacts, mj_forward) current
  bool tinted = false;     // draw in the physics colour
  bool simulated = false;  // a simulated state (contacts current): its ZMP is the contacts' centre of
                           // pressure; else a reference state (qvel, qacc set): the dynamic ZMP
};

// A copy of the humanoid's model with display settings: offscreen buffer of width x height
// pixels (mjr_makeContext sizes its framebuffer from it), contact forces at 1 mm/N (MuJoCo's
// 5 mm/N draws a body weight as a 3.5 m arrow), a light haze. Null if MuJoCo cannot copy.
physics::MjModelPtr MakeDisplayModel(const mjModel* m, int width, int height);
// A display model made ready for a crowd `extent_m` across (SetCrowdView's camera): the floor
// plane 2 km across (the physics model's is 100 m) and the far clipping plane past the crowd.
void FitDisplayToCrowd(mjModel* display, double extent_m);

class WalkScene {
 public:
  explicit WalkScene(const mjModel* m, int max_geoms = 6000);
  ~WalkScene();
  WalkScene(const WalkScene&) = delete;
  WalkScene& operator=(const WalkScene&) = delete;

  // Rebuilds the scene from the figures (at least one) and points the camera at
  // `look_at` (world; e.g. the root of the figures, at hip height).
  void Update(const mjModel* m, const physics::Humanoid& humanoid, std::span<const Figure> figures,
              const OverlayOptions& overlays, const Eigen::Vector3d& look_at);

  // Side on (the walk goes left to right), or, for two figures side by side (kBothOffsetM
  // apart in y), at an angle from ahead so that neither hides the other.
  void SetSideView(bool two_figures);
  // From ahead, to the side and above, far enough back for a crowd `extent_m` across.
  void SetCrowdView(double extent_m);

  mjvScene* scene() { return &scene_; }
  mjvCamera* camera() { return &camera_; }

 private:
  // Overwrites the kinematics of a reference figure's d (the dynamic ZMP recomputes them).
  void AddOverlays(const mjModel* m, const physics::Humanoid& humanoid, const Figure& figure, const OverlayOptions& o);
  mjvGeom* NewGeom();  // null when the scene is full

  mjvScene scene_;
  mjvOption option_;
  mjvCamera camera_;
  mjvPerturb perturb_;
};

// The point the camera follows: the mean root position of the figures, at the model's
// standing root height above the floor so that the view does not bob with each step.
Eigen::Vector3d FollowPoint(const physics::Humanoid& humanoid, std::span<const Figure> figures);

}  // namespace gaitspace::render
