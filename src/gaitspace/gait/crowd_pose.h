// CrowdPoseEvaluator: blended poses of a crowd, every character with its own gait weights and
// phase, at a cost that does not depend on how many gaits the set has (DESIGN §3: a blend of
// any number of gaits is one PostureSeries). A job in the ozz style: plain data in (weights,
// phases), plain data out (float arrays), sizes checked by Validate.
//
// Layout. SetWeights collapses a character's blend (BlendGaits' formula, weights in the set's
// order) into one Fourier series of its own in float: m = dimension() coordinates x (2H + 1)
// terms (the constant, then sin and cos of harmonic h at terms 2h - 1 and 2h), in a slot. Slots
// are grouped in blocks of kBlockSize = 16, structure of arrays: block b holds, for coordinate i
// and term k, the 16 slots' coefficients side by side at row i (2H + 1) + k, so a block is
// evaluated with whole-register fused multiply-adds and read front to back once. The shared
// clips (m = 66, H = 2): 1320 bytes per character.
//
// Evaluate, per block of 16 slots:
//  - one sincos of 2 pi phase (phase reduced exactly in double to a quadrant and [-pi/4, pi/4],
//    then float polynomials), higher harmonics by the angle-addition recurrence;
//  - every posture coordinate, constant + sum_h S_h sin + C_h cos;
//  - per rotation block, exp(v) as a quaternion (cos(|v|/2), sin(|v|/2) / |v| v) from degree-4
//    polynomials in |v|^2 (no sqrt, sin or cos per joint; error < 1e-7 for |v| <= pi; blocks
//    with a lane beyond, rare: strong extrapolation, take a second vector pass that first
//    subtracts 2 pi k from |v|), times the joint's reference quaternion; stored
//    character-major by the vectoriser's interleave.
// The float result matches the double reference (BlendGaits + PostureSeries::Evaluate +
// RotationExp + reference) to ~1e-6 rad and ~1e-6 m (tests/gait/crowd_pose_test.cc); the speed
// is measured by bench/crowd_bench.cc.
//
// Outputs, per character (layouts below): unit quaternions (w, x, y, z) for the body root's
// orientation in the canonical frame C (reference(body_root) exp(v), DESIGN §2) and then each
// three-rotation joint's LOCAL rotation (reference(joint) exp(v)), in the posture's block order
// (rotation_joints()); the body root's position in C with the forward travel added back,
// x = forward residual + (speed / frequency) phase, phase in strides from the left heel strike
// (float: at 1 km from the origin x resolves 0.1 mm); every other rotation channel's raw angle
// (angle_channels()). Joints above the body root and position channels below it are static
// (PostureSpace::static_values()) and not output. Quaternion signs follow exp(v) (w of the
// reference taken >= 0), so they are continuous over the phase.
//
// Shared series. Characters that share a blend need not each hold its series: AddSharedWeights
// (or AddSharedSeries) collapses the blend once and tabulates its poses, in double, at
// table_samples() = 128 H phases over the stride (plus 3 for the wrap); UseShared gives a
// character that blend, and Evaluate interpolates its pose from the table, cubic Lagrange through
// the 4 nearest samples (for a posture coordinate the error is ~0.02 (2 pi h / samples)^4 of
// harmonic h's amplitude; the quaternions, nonlinear in them, come close: 2e-7 rad on the shared
// clips, as a series of its own, 3.4e-6 rad on the tests' rig with rotations beyond pi). Such a character's whole state is its series and
// slot indices, frequency and speed: 24 bytes. The table, (table_samples() + 3) x a padded row
// of the outputs' floats (116 KB on the shared clips), serves any number. Interpolating is ~2x
// as fast as a series of the character's own while the tables stay in L2 (bench/crowd_bench.cc
// BM_CrowdShared). Create starts every character on shared series 0, the set's average gait;
// SetWeights or SetSeries gives a character a series of its own (1320 bytes on the shared
// clips), UseShared takes it away again.
//
// The hot loop is compiled three times, for AVX-512 (F/BW/DQ/VL), AVX2 + FMA and baseline
// x86-64 (SSE2), and Create picks the best the CPU has (CrowdPoseKernel; SetKernel forces one).
// Results are deterministic for one kernel (same inputs, bit-identical outputs); kernels differ
// in the last bits (FMA rounds once), all within the accuracy above.
#pragma once

#include <cassert>
#include <cstddef>
#include <new>
#include <span>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/gait/posture_series.h"

namespace gaitspace::gait {

// Which compiled copy of the hot loop runs.
enum class CrowdPoseKernel {
  kAuto,      // the best this CPU supports
  kBaseline,  // x86-64 (SSE2) or whatever the build targets
  kAvx2,      // AVX2 + FMA (x86-64-v3)
  kAvx512,    // AVX-512 F/BW/DQ/VL (x86-64-v4)
};

// Output arrays of CrowdPoseEvaluator::Evaluate, character-major (character c's data is
// contiguous), sizes exactly as stated.
struct CrowdPoseOutput {
  std::span<float> rotations;       // (num_characters x num_rotations() x 4): w, x, y, z
  std::span<float> root_positions;  // (num_characters x 3): x, y, z of the body root in C, m
  std::span<float> angles;          // (num_characters x num_angles()), rad; empty if no angles
};

class CrowdPoseEvaluator {
 public:
  static constexpr int kBlockSize = 16;         // characters per SIMD block
  static constexpr int kMaxCharacters = 1 << 24;
  static constexpr int kMaxHarmonics = 64;  // as gait-set files allow
  // |v| up to which exp(v) takes the polynomials directly (beyond: reduced by 2 pi k first).
  static constexpr double kPolynomialMaxAngle = 3.14159265358979323846;

  // Errors: num_characters outside [1, kMaxCharacters], an empty set, a set without a posture
  // space or whose gaits' sizes do not match it, a harmonic outside [1, kMaxHarmonics]. Every character starts with all weights 0 (the
  // set's average gait) on shared series 0.
  static Expected<CrowdPoseEvaluator> Create(const GaitSet& set, int num_characters);

  // Collapses BlendGaits(set, weights) into character's series. weights: (num_gaits()), in the
  // set's order, finite. Errors (the character keeps its previous series): character out of
  // [0, num_characters()), wrong number of weights, a non-finite weight, a blend whose stride
  // frequency is not positive. Cost: O(num_gaits() x posture dimension x (2H + 1)).
  Status SetWeights(int character, std::span<const double> weights);
  // Any series of this space (dimension() rows, at most harmonics() harmonics, finite numbers,
  // positive frequency), e.g. a blend built elsewhere.
  Status SetSeries(int character, const PostureSeries& series);

  // A blend for many characters (see Shared series above): collapsed and tabulated once, its
  // index returned. Errors as SetWeights' and SetSeries'. Cost: SetWeights' + table_samples()
  // double poses.
  Expected<int> AddSharedWeights(std::span<const double> weights);
  Expected<int> AddSharedSeries(const PostureSeries& series);
  // Gives character the shared series `shared` (in [0, num_shared())), freeing its own series if
  // it had one. Errors: either index out of range.
  Status UseShared(int character, int shared);
  // The shared series character uses, -1 if it has its own (character in [0, num_characters())).
  int shared_of(int character) const {
    assert(character >= 0 && character < num_characters_);
    return shared_of_[static_cast<size_t>(character)];
  }
  int num_shared() const { return static_cast<int>(shared_.size()); }
  // Samples of a shared series' table per stride (128 H).
  int table_samples() const { return table_samples_; }
  // Bytes the crowd's state holds: per character (index, frequency, speed), own series (their
  // blocks, lane owners and strides, grown in blocks of kBlockSize and kept when freed) and
  // shared tables. Set-wide constants (the gaits' series, the layout) are not counted.
  size_t state_bytes() const;

  // Whether `kernel` can run here (kAuto and kBaseline always can); its name ("avx2", ...).
  static bool Supports(CrowdPoseKernel kernel);
  static const char* KernelName(CrowdPoseKernel kernel);
  // Forces a kernel (kAuto: the best supported); an error if !Supports(kernel).
  Status SetKernel(CrowdPoseKernel kernel);
  // The kernel Evaluate runs (never kAuto).
  CrowdPoseKernel kernel() const { return kernel_; }

  // Checks the sizes of Evaluate's arguments; the error names the array and the size expected.
  // phases: (num_characters()).
  Status Validate(std::span<const double> phases, const CrowdPoseOutput& output) const;
  // Poses of every character at its phase (strides, any real number; a non-finite phase gives
  // a non-finite pose). Fails only when Validate does, before writing anything. Thread-safe:
  // no state is written but `output`.
  Status Evaluate(std::span<const double> phases, const CrowdPoseOutput& output) const;

  // phases[c] += dt frequency_hz(c), the usual way to move a crowd on. phases: (num_characters())
  // (asserted).
  void AdvancePhases(double dt, std::span<double> phases) const;

  int num_characters() const { return num_characters_; }
  int num_gaits() const { return num_gaits_; }
  int dimension() const { return dimension_; }
  int harmonics() const { return harmonics_; }
  // Quaternions per character: 1 (the body root) + the three-rotation joints below it.
  int num_rotations() const { return static_cast<int>(rotation_joints_.size()); }
  int num_angles() const { return static_cast<int>(angle_channels_.size()); }
  // Skeleton joint of each output quaternion ((num_rotations()); [0] is the body root).
  const std::vector<int>& rotation_joints() const { return rotation_joints_; }
  // Clip channel of each output angle ((num_angles())).
  const std::vector<int>& angle_channels() const { return angle_channels_; }
  // Character's blended stride frequency and mean speed (character in [0, num_characters())).
  double frequency_hz(int character) const {
    assert(character >= 0 && character < num_characters_);
    return frequency_hz_[static_cast<size_t>(character)];
  }
  double speed_mps(int character) const {
    assert(character >= 0 && character < num_characters_);
    return speed_mps_[static_cast<size_t>(character)];
  }

 private:
  struct alignas(64) Lanes {
    float v[kBlockSize];
  };
  struct Shared {
    double frequency_hz = 0, speed_mps = 0;
  };
  // Allocates on 64-byte boundaries: a table's rows start on cache lines (aligned vector loads).
  template <class T>
  struct CacheLineAllocator {
    using value_type = T;
    CacheLineAllocator() = default;
    template <class U>
    CacheLineAllocator(const CacheLineAllocator<U>&) {}  // NOLINT: rebinding, as std::allocator
    T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{64})); }
    void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t{64}); }
    bool operator==(const CacheLineAllocator&) const { return true; }
  };
  // Blends weights into scratch_rows_ (BlendGaits' formula), checked as SetWeights documents.
  Status CollapseWeights(std::span<const double> weights, double* frequency_hz, double* speed_mps);
  // Copies series into scratch_rows_, checked as SetSeries documents.
  Status CopySeries(const PostureSeries& series);
  Status CheckCharacter(int character) const;
  // Character's own series from rows (dimension() * terms_), in its slot (taken if it had none).
  void Store(int character, const double* rows, double frequency_hz, double speed_mps);
  void ReleaseSlot(int character);
  // A shared series from rows: its table appended.
  int AddShared(const double* rows, double frequency_hz, double speed_mps);

  CrowdPoseKernel kernel_ = CrowdPoseKernel::kBaseline;
  int num_characters_ = 0;
  int num_gaits_ = 0;
  int dimension_ = 0;  // m
  int harmonics_ = 0;  // H
  int terms_ = 0;      // 2H + 1
  int root_position_column_ = 0;
  std::vector<int> rotation_joints_;   // (num_rotations())
  std::vector<int> rotation_columns_;  // (num_rotations()): first of the 3 posture coordinates
  std::vector<float> references_;      // (num_rotations() x 4): reference quaternions w, x, y, z
  std::vector<int> angle_channels_;    // (num_angles())
  std::vector<int> angle_columns_;     // (num_angles())
  // Each gait's series in row order (row i * terms_ + k as in the blocks), double:
  std::vector<double> gait_rows_;      // (num_gaits() x dimension() * terms_)
  std::vector<double> gait_frequency_hz_, gait_speed_mps_;  // (num_gaits())
  std::vector<std::string> gait_names_;                     // (num_gaits())
  std::vector<double> scratch_rows_;   // (dimension() * terms_), SetWeights' accumulator
  std::vector<double> references_d_;   // (num_rotations() x 4): references_ in double
  // Per character:
  std::vector<int> shared_of_;                    // (num_characters): shared series, -1 = own
  int num_on_shared_ = 0;                         // characters with shared_of_ >= 0
  std::vector<double> frequency_hz_, speed_mps_;  // (num_characters)
  // Own series, one slot each: block b, row r at blocks_[b * dimension() * terms_ + r], lane
  // = slot % kBlockSize.
  std::vector<int> slot_of_;             // (num_characters): its slot, -1 = none
  std::vector<Lanes> blocks_;            // (num_blocks x dimension() * terms_)
  std::vector<int> slot_characters_;     // (num_blocks * kBlockSize): the slot's character, -1 free
  std::vector<double> stride_m_;         // (num_blocks * kBlockSize): speed / frequency
  std::vector<int> free_slots_;          // slots released by UseShared, reused last-in first
  int used_slots_ = 0;                   // slots ever taken: [0, used_slots_)
  // Shared series: table t, sample row k (phase (k - 1) / table_samples_) at
  // tables_[(t * table_rows_ + k) * row_floats_]: rotations, root x (forward residual), y, z,
  // angles, zero padding.
  int table_samples_ = 0;
  int table_rows_ = 0;                   // table_samples_ + 3
  int row_floats_ = 0;                   // 4 num_rotations() and 3 + num_angles(), each to kBlockSize
  std::vector<Shared> shared_;           // (num_shared())
  std::vector<double> shared_stride_m_;  // (num_shared()): speed / frequency, as the kernel reads it
  std::vector<float, CacheLineAllocator<float>> tables_;  // (num_shared() x table_rows_ x row_floats_)
};

}  // namespace gaitspace::gait
