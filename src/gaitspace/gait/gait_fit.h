// Fitting a gait model to a clip (DESIGN §3): gait cycles (gait_cycles.h: a seamless loop, or the
// best segment of steady strides, in place or travelling) -> canonical frame and speed -> posture matrix -> PCA (K components) -> Fourier fit
// -> phase alignment to the left heel strike. The Fourier fit is linear where each frame's phase
// is known: a loop's from its length, a take's from its left heel strikes (each stride one
// period, so an irregular take does not drift out of phase); otherwise the frequency is fitted
// too (Ceres, multi-start, near the strikes' period).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/fourier_fit.h"
#include "gaitspace/gait/gait_model.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::gait {

struct GaitFitOptions {
  std::string name;            // the model's name
  int num_components = 4;      // K, paper: 4
  // 0: the paper's form, harmonics {1}, {1}, {2}, {2} (K <= 4); H >= 1: harmonics 1..H for
  // every component (the generalisation beyond the paper).
  int harmonics = 0;
  GaitCycleOptions cycles;  // how the gait is found in each clip (gait_cycles.h)
  // A posture space to fit in (the first gait's, when fitting a set), else one is built from
  // this clip. Its skeleton must equal the clip's.
  std::shared_ptr<const PostureSpace> space;
  bool IsValid(std::string* error) const;
};

// What a fit achieved (names as in `gaitspace fit --json`).
struct GaitFitSummary {
  // The segment fitted (first clip's first frame; frames and strides summed over the clips).
  int first_frame = 0, num_frames = 0, num_cycles = 0;
  int num_clips = 1;  // clips fitted together
  double period_s = 0, frequency_hz = 0, speed_mps = 0;
  double variance_explained = 0;   // by the K principal components
  double fit_r2 = 0;               // of the Fourier fit on the PC coefficients
  double rms_angle_error_deg = 0;  // model vs data, every joint rotation (root included)
  // Model vs data, every body joint, canonical frame; the data without the slow drift of its
  // root (a take that speeds up or drifts sideways: fitted as the steady gait about it).
  double rms_position_error_m = 0;
  double compression_ratio = 0;     // clip channel values / model numbers
  // At the feet (ankles and foot leaves; contact by height, foot_contact.h): model vs data
  // (without its root's drift, as above) while the data's point is on the floor, and the skate (horizontal travel on the floor per
  // metre walked, mean over the points) of the data and of the model by their own contacts.
  double stance_foot_error_m = 0;
  double data_skate_m_per_m = 0;
  double model_skate_m_per_m = 0;
  double left_heel_strike_phase = 0;  // of the unaligned fit (the shift applied)
  FourierFitSummary fourier;
  std::string BriefReport() const;
};

Expected<GaitModel> FitGait(const motion::Motion& motion, const GaitFitOptions& options,
                            GaitFitSummary* summary = nullptr);

// Several clips of one style fitted as one gait (all on one skeleton). Each clip's frames are put
// on the common gait phase u (strides, 0 at a left heel strike): by its own left heel strikes,
// each stride one unit of u, or, for a loop, by a fit of the clip alone (in the shared posture
// space) at u = f t - shift; the PCA then pools all frames, and the sines of each component are
// a linear least-squares fit over u. Frequency and speed are the frame-weighted means of the
// clips'. Errors name the clip ("clip 2: ..."). One clip is FitGait above.
Expected<GaitModel> FitGait(std::span<const motion::Motion* const> clips, const GaitFitOptions& options,
                            GaitFitSummary* summary = nullptr);

}  // namespace gaitspace::gait
