#include "gaitspace/gait/crowd_pose.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

// One copy of the hot loop per instruction set (crowd_pose.h: CrowdPoseKernel). The feature
// lists are spelled out (rather than arch=x86-64-v3/v4) so that they match what
// __builtin_cpu_supports can check on both GCC and clang.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define GAITSPACE_CROWD_X86 1
#define GAITSPACE_TARGET_AVX2 __attribute__((target("avx2,fma,bmi,bmi2")))
#define GAITSPACE_TARGET_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx2,fma,bmi,bmi2")))
#endif

// clang does not see that the lane loops' local arrays and the series do not overlap (GCC
// does); this tells it, for the loops marked.
#if defined(__clang__)
#define GAITSPACE_LANES _Pragma("clang loop vectorize(assume_safety)")
#else
#define GAITSPACE_LANES
#endif

#if defined(__GNUC__) || defined(__clang__)
#define GAITSPACE_INLINE inline __attribute__((always_inline))
#define GAITSPACE_PREFETCH(p) __builtin_prefetch(p)
#else
#define GAITSPACE_INLINE inline
#define GAITSPACE_PREFETCH(p) ((void)(p))
#endif

namespace gaitspace::gait {

namespace {

constexpr int kL = CrowdPoseEvaluator::kBlockSize;

// sin and cos on [-pi/4, pi/4], float (Cephes sinf/cosf; relative error ~1e-7).
constexpr float kSin1 = -1.6666654611e-1f, kSin2 = 8.3321608736e-3f, kSin3 = -1.9515295891e-4f;
constexpr float kCos1 = 4.166664568298827e-2f, kCos2 = -1.388731625493765e-3f, kCos3 = 2.443315711809948e-5f;

// exp map, t = |v|^2 in [0, pi^2]: cos(|v|/2) and sin(|v|/2)/|v| as degree-4 polynomials in t
// (least squares on Chebyshev nodes; max error 6e-8 and 4e-9 with float coefficients).
constexpr float kExpC0 = 9.999999532e-01f, kExpC1 = -1.249997627e-01f, kExpC2 = 2.603973683e-03f,
                kExpC3 = -2.164635457e-05f, kExpC4 = 9.044208597e-08f;
constexpr float kExpS0 = 4.999999979e-01f, kExpS1 = -2.083332246e-02f, kExpS2 = 2.604078317e-04f,
                kExpS3 = -1.547581735e-06f, kExpS4 = 5.088214830e-09f;
constexpr float kPolynomialMaxT =
    static_cast<float>(CrowdPoseEvaluator::kPolynomialMaxAngle * CrowdPoseEvaluator::kPolynomialMaxAngle);

// 2 pi split in a float and its remainder (Cody-Waite), and 1 / (2 pi).
constexpr float kTwoPiHigh = 6.28318548202514648f;
constexpr float kTwoPiLow = static_cast<float>(2.0 * std::numbers::pi - 6.28318548202514648);
constexpr float kInverseTwoPi = static_cast<float>(0.5 / std::numbers::pi);
constexpr float kFloatRoundMagic = 12582912.0f;  // 1.5 2^23: rounds |x| < 2^22 to an integer

// Crowds whose series take more than this prefetch the next block in software. Measured on the
// shared clips: at 10k characters (13 MB) +6% on a quiet machine and up to 2x while other jobs
// share the L3; at 1k (1.3 MB) it cost 7%, so small crowds leave it to the hardware.
constexpr size_t kPrefetchBytes = size_t{4} << 20;

// Adding then subtracting 1.5 2^52 rounds a double with |x| < 2^51 to the nearest integer
// (round-half-even), in SIMD and without an int conversion.
constexpr double kRoundMagic = 6755399441055744.0;
constexpr double kRoundLimit = 2251799813685248.0;  // 2^51

struct KernelArgs {
  const float* blocks = nullptr;  // (num_blocks x rows_per_block x kL)
  int rows_per_block = 0;         // dimension * terms
  int harmonics = 0;
  const double* stride_m = nullptr;        // (num_blocks * kL)
  const int* slot_characters = nullptr;    // (num_blocks * kL): the lane's character, -1 none
  const double* phases = nullptr;          // (num_characters)
  int num_blocks = 0;
  int root_column = 0;
  const int* rotation_columns = nullptr;  // (num_rotations)
  const float* references = nullptr;      // (num_rotations x 4)
  int num_rotations = 0;
  const int* angle_columns = nullptr;  // (num_angles)
  int num_angles = 0;
  bool prefetch = false;
  float* basis = nullptr;  // scratch: ((2 harmonics + 1) x kL)
  float* discard = nullptr;  // scratch: (num_rotations x 4 + 3 + num_angles), free lanes' outputs
  float* rotations = nullptr;
  float* root_positions = nullptr;
  float* angles = nullptr;
};

// mask ? a : b, bitwise: a conditional keep-the-old-value written with ?: becomes a conditional
// store or load for GCC, and the loop no longer vectorises.
GAITSPACE_INLINE float Select(std::uint32_t mask, float a, float b) {
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & mask) | (std::bit_cast<std::uint32_t>(b) & ~mask));
}

// One posture coordinate for the kL lanes of a block: row points at its (terms x kL) floats.
template <int kTerms>
GAITSPACE_INLINE void EvaluateCoordinate(const float* __restrict row, const float* __restrict basis, int terms,
                                         float* __restrict out) {
  const int n = kTerms > 0 ? kTerms : terms;
  for (int l = 0; l < kL; ++l) out[l] = row[l];
  for (int t = 1; t < n; ++t) {
    for (int l = 0; l < kL; ++l) out[l] += row[t * kL + l] * basis[t * kL + l];
  }
}

// Poses of block b. kTerms = 2H + 1 when known at compile time, else 0.
template <int kTerms>
GAITSPACE_INLINE void EvaluateBlock(const KernelArgs& a, int b) {
  const int terms = kTerms > 0 ? kTerms : 2 * a.harmonics + 1;
  const int first = b * kL;
  const int* character = a.slot_characters + first;  // lanes of free slots (-1) are not written
  const float* __restrict block = a.blocks + static_cast<size_t>(b) * a.rows_per_block * kL;
  float* __restrict basis = a.basis;

  alignas(64) double phase[kL];
  for (int l = 0; l < kL; ++l) phase[l] = character[l] >= 0 ? a.phases[character[l]] : 0.0;
  // Each lane's outputs; a free lane writes into the discard scratch (no branch per write).
  float* rotation_out[kL];
  float* root_out[kL];
  float* angle_out[kL];
  for (int l = 0; l < kL; ++l) {
    const size_t c = static_cast<size_t>(character[l]);
    const bool used = character[l] >= 0;
    rotation_out[l] = used ? a.rotations + c * a.num_rotations * 4 : a.discard;
    root_out[l] = used ? a.root_positions + c * 3 : a.discard + a.num_rotations * 4;
    angle_out[l] = used ? a.angles + c * a.num_angles : a.discard + a.num_rotations * 4 + 3;
  }

  // Harmonic 1: the phase reduced exactly (in double) to x in [-pi/4, pi/4] and a quadrant q in
  // {-2, ..., 2}, sin 2 pi phase = sin(x + q pi / 2). Two loops, each of one width of lanes.
  alignas(64) float x_lanes[kL], q_lanes[kL];
  for (int l = 0; l < kL; ++l) {
    const double q4 = 4.0 * phase[l];
    const double n = (q4 + kRoundMagic) - kRoundMagic;
    const bool in_range = std::abs(q4) < kRoundLimit;
    const double r = in_range ? q4 - n : q4 * 0.0;  // [-1/2, 1/2] quarter strides; NaN stays NaN
    const double q = in_range ? n - 4.0 * ((0.25 * n + kRoundMagic) - kRoundMagic) : 0.0;
    x_lanes[l] = static_cast<float>(r * (std::numbers::pi / 2));
    q_lanes[l] = static_cast<float>(q);
  }
  for (int l = 0; l < kL; ++l) {
    const float x = x_lanes[l], q = q_lanes[l];
    const float x2 = x * x;
    const float s = x + x * x2 * (kSin1 + x2 * (kSin2 + x2 * kSin3));
    const float c = 1.0f - 0.5f * x2 + x2 * x2 * (kCos1 + x2 * (kCos2 + x2 * kCos3));
    // q = 1: (c, -s); q = +-2: (-s, -c); q = -1: (-c, s). Bitwise | keeps the loop branch-free.
    const bool swap = std::abs(q) == 1.0f;
    const bool sin_negative = (q < 0.0f) | (q > 1.5f);
    const bool cos_negative = (q > 0.5f) | (q < -1.5f);
    const float s_swapped = swap ? c : s;
    const float c_swapped = swap ? s : c;
    basis[1 * kL + l] = sin_negative ? -s_swapped : s_swapped;
    basis[2 * kL + l] = cos_negative ? -c_swapped : c_swapped;
  }
  // sin((h+1)x) = sin(hx) cos x + cos(hx) sin x, cos((h+1)x) = cos(hx) cos x - sin(hx) sin x.
  for (int t = 3; t < terms; t += 2) {
    for (int l = 0; l < kL; ++l) {
      const float s1 = basis[1 * kL + l], c1 = basis[2 * kL + l];
      const float sh = basis[(t - 2) * kL + l], ch = basis[(t - 1) * kL + l];
      basis[t * kL + l] = sh * c1 + ch * s1;
      basis[(t + 1) * kL + l] = ch * c1 - sh * s1;
    }
  }

  const size_t coordinate_stride = static_cast<size_t>(terms) * kL;
  alignas(64) float vx[kL], vy[kL], vz[kL];

  // Root position: posture (height, forward residual, lateral) -> (x, y, z) in C.
  {
    const float* row = block + static_cast<size_t>(a.root_column) * coordinate_stride;
    EvaluateCoordinate<kTerms>(row, basis, terms, vz);
    EvaluateCoordinate<kTerms>(row + coordinate_stride, basis, terms, vx);
    EvaluateCoordinate<kTerms>(row + 2 * coordinate_stride, basis, terms, vy);
    const double* stride = a.stride_m + first;
    for (int l = 0; l < kL; ++l) {
      float* out = root_out[l];
      out[0] = static_cast<float>(static_cast<double>(vx[l]) + stride[l] * phase[l]);
      out[1] = vy[l];
      out[2] = vz[l];
    }
  }

  for (int r = 0; r < a.num_rotations; ++r) {
    const float* row = block + static_cast<size_t>(a.rotation_columns[r]) * coordinate_stride;
    if (a.prefetch && b + 1 < a.num_blocks) {
      // The next block's rows of this rotation.
      const char* next = reinterpret_cast<const char*>(row + static_cast<size_t>(a.rows_per_block) * kL);
      for (size_t k = 0; k < 3 * coordinate_stride * sizeof(float); k += 64) GAITSPACE_PREFETCH(next + k);
    }
    if constexpr (kTerms == 0) {
      EvaluateCoordinate<kTerms>(row, basis, terms, vx);
      EvaluateCoordinate<kTerms>(row + coordinate_stride, basis, terms, vy);
      EvaluateCoordinate<kTerms>(row + 2 * coordinate_stride, basis, terms, vz);
    }
    const float rw = a.references[4 * r + 0], rx = a.references[4 * r + 1];
    const float ry = a.references[4 * r + 2], rz = a.references[4 * r + 3];
    // Per lane w, x, y, z: written interleaved, the vectoriser transposes in registers.
    alignas(64) float q[4 * kL];
    int beyond = 0;  // an integer OR vectorises, a float max reduction would not
    GAITSPACE_LANES
    for (int l = 0; l < kL; ++l) {
      float x, y, z;
      if constexpr (kTerms > 0) {
        // The series fused into the same loop (kTerms known: the term loop unrolls).
        x = row[l];
        y = row[coordinate_stride + l];
        z = row[2 * coordinate_stride + l];
        for (int t = 1; t < kTerms; ++t) {
          const float bt = basis[t * kL + l];
          x += row[t * kL + l] * bt;
          y += row[coordinate_stride + t * kL + l] * bt;
          z += row[2 * coordinate_stride + t * kL + l] * bt;
        }
        vx[l] = x;  // kept for the fallback below
        vy[l] = y;
        vz[l] = z;
      } else {
        x = vx[l];
        y = vy[l];
        z = vz[l];
      }
      const float t = x * x + y * y + z * z;
      // exp(v) = (c, s v); q = ref * exp(v).
      const float c = kExpC0 + t * (kExpC1 + t * (kExpC2 + t * (kExpC3 + t * kExpC4)));
      const float s = kExpS0 + t * (kExpS1 + t * (kExpS2 + t * (kExpS3 + t * kExpS4)));
      q[4 * l + 0] = c * rw - s * (rx * x + ry * y + rz * z);
      q[4 * l + 1] = c * rx + s * (rw * x + ry * z - rz * y);
      q[4 * l + 2] = c * ry + s * (rw * y - rx * z + rz * x);
      q[4 * l + 3] = c * rz + s * (rw * z + rx * y - ry * x);
      beyond |= t > kPolynomialMaxT ? 1 : 0;
    }
    if (beyond) {
      // Rare (|v| > pi: strong extrapolation). exp is 2 pi periodic up to sign: with |v| =
      // theta' + 2 pi k, |theta'| <= pi, exp(v) = (-1)^k (cos(theta'/2), sin(theta'/2)/theta'
      // theta'/|v| v), the same polynomials at theta'^2. Vectorised over the block, lanes
      // within pi keep their value; 1/|v| from a bit-level guess and three Newton steps
      // (relative error ~1e-7), as std::sqrt does not vectorise (errno). k is exact up to
      // |v| = 2^22 2 pi, where a float |v| no longer resolves a turn anyway.
      for (int l = 0; l < kL; ++l) {
        const float x = vx[l], y = vy[l], z = vz[l];
        const float t = x * x + y * y + z * z;
        float inverse = std::bit_cast<float>(0x5f3759dfu - (std::bit_cast<std::uint32_t>(t) >> 1));
        inverse = inverse * (1.5f - 0.5f * t * inverse * inverse);  // Newton, three times
        inverse = inverse * (1.5f - 0.5f * t * inverse * inverse);
        inverse = inverse * (1.5f - 0.5f * t * inverse * inverse);
        const float theta = t * inverse;
        const float k = (theta * kInverseTwoPi + kFloatRoundMagic) - kFloatRoundMagic;
        const float reduced = (theta - k * kTwoPiHigh) - k * kTwoPiLow;
        const float t2 = reduced * reduced;
        const float half_k = (0.5f * k + kFloatRoundMagic) - kFloatRoundMagic;
        const float sign = k == 2.0f * half_k ? 1.0f : -1.0f;  // (-1)^k
        const float c = sign * (kExpC0 + t2 * (kExpC1 + t2 * (kExpC2 + t2 * (kExpC3 + t2 * kExpC4))));
        const float s =
            sign * (kExpS0 + t2 * (kExpS1 + t2 * (kExpS2 + t2 * (kExpS3 + t2 * kExpS4)))) * (reduced * inverse);
        const float w_big = c * rw - s * (rx * x + ry * y + rz * z);
        const float x_big = c * rx + s * (rw * x + ry * z - rz * y);
        const float y_big = c * ry + s * (rw * y - rx * z + rz * x);
        const float z_big = c * rz + s * (rw * z + rx * y - ry * x);
        const std::uint32_t big = t > kPolynomialMaxT ? ~0u : 0u;
        q[4 * l + 0] = Select(big, w_big, q[4 * l + 0]);
        q[4 * l + 1] = Select(big, x_big, q[4 * l + 1]);
        q[4 * l + 2] = Select(big, y_big, q[4 * l + 2]);
        q[4 * l + 3] = Select(big, z_big, q[4 * l + 3]);
      }
    }
    for (int l = 0; l < kL; ++l) std::memcpy(rotation_out[l] + 4 * r, q + 4 * l, 4 * sizeof(float));
  }

  for (int k = 0; k < a.num_angles; ++k) {
    EvaluateCoordinate<kTerms>(block + static_cast<size_t>(a.angle_columns[k]) * coordinate_stride, basis, terms, vx);
    for (int l = 0; l < kL; ++l) angle_out[l][k] = vx[l];
  }
}

template <int kTerms>
GAITSPACE_INLINE void EvaluateBlocks(const KernelArgs& a) {
  for (int b = 0; b < a.num_blocks; ++b) EvaluateBlock<kTerms>(a, b);
}

GAITSPACE_INLINE void RunKernelBody(const KernelArgs& a) {
  switch (a.harmonics) {
    case 1:
      EvaluateBlocks<3>(a);
      break;
    case 2:
      EvaluateBlocks<5>(a);
      break;
    case 3:
      EvaluateBlocks<7>(a);
      break;
    case 4:
      EvaluateBlocks<9>(a);
      break;
    default:
      EvaluateBlocks<0>(a);
      break;
  }
}

// Characters on a shared series: their poses interpolated from its table.
struct TableArgs {
  const int* shared_of = nullptr;  // (num_characters): the table, -1 = own series (skipped)
  const double* phases = nullptr;  // (num_characters)
  int num_characters = 0;
  const float* tables = nullptr;      // (num_shared x table_rows x row_floats)
  const double* stride_m = nullptr;   // (num_shared)
  int table_samples = 0;
  int table_rows = 0;
  int row_floats = 0;
  int num_rotations = 0;
  int rotation_vectors = 0;  // ceil(4 num_rotations / kL): the row's rotation part, padded
  int num_angles = 0;
  float* rotations = nullptr;
  float* root_positions = nullptr;
  float* angles = nullptr;
};

// out = sum_k w[k] row_k over n floats, rows `stride` floats apart.
GAITSPACE_INLINE void Interpolate(const float* __restrict row, size_t stride, const float* __restrict w, int n,
                                  float* __restrict out) {
  const float w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3];
  for (int j = 0; j < n; ++j) {
    out[j] = w0 * row[j] + w1 * row[stride + j] + w2 * row[2 * stride + j] + w3 * row[3 * stride + j];
  }
}

// The same for kL floats.
GAITSPACE_INLINE void InterpolateLanes(const float* __restrict row, size_t stride, float w0, float w1, float w2, float w3,
                                       float* __restrict out) {
  for (int j = 0; j < kL; ++j) {
    out[j] = w0 * row[j] + w1 * row[stride + j] + w2 * row[2 * stride + j] + w3 * row[3 * stride + j];
  }
}

// Writes whole vectors of kL floats for each character's rotations, up to kL - 1 floats into
// the next character's: the next character is written after (by this loop or by the own-series
// kernel, which runs second); only the last ones, whose vectors would pass the array's end, take
// the exact-length loop.
GAITSPACE_INLINE void RunTableBody(const TableArgs& a) {
  const size_t row_floats = static_cast<size_t>(a.row_floats);
  const int rotation_floats = 4 * a.num_rotations;
  const size_t rotations_size = static_cast<size_t>(a.num_characters) * rotation_floats;
  const size_t padded_rotations = static_cast<size_t>(a.rotation_vectors) * kL;
  for (int c = 0; c < a.num_characters; ++c) {
    const int t = a.shared_of[c];
    if (t < 0) continue;
    const double phase = a.phases[c];
    float* rotations = a.rotations + static_cast<size_t>(c) * rotation_floats;
    float* root = a.root_positions + static_cast<size_t>(c) * 3;
    float* angles = a.angles + static_cast<size_t>(c) * a.num_angles;
    if (!std::isfinite(phase)) {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      std::fill(rotations, rotations + rotation_floats, nan);
      std::fill(root, root + 3, nan);
      std::fill(angles, angles + a.num_angles, nan);
      continue;
    }
    // Samples i - 1 .. i + 2 (table rows i .. i + 3) around u = the stride's fraction x samples;
    // cubic Lagrange weights at s = u - i in [0, 1].
    const double u = (phase - std::floor(phase)) * a.table_samples;
    const int i = std::min(static_cast<int>(u), a.table_samples - 1);
    const float s = static_cast<float>(u - i);
    const float sp = s + 1.0f, sm = s - 1.0f, sm2 = s - 2.0f;
    const float w[4] = {-s * sm * sm2 * (1.0f / 6.0f), sp * sm * sm2 * 0.5f, -sp * s * sm2 * 0.5f,
                        sp * s * sm * (1.0f / 6.0f)};
    const float* row = a.tables + (static_cast<size_t>(t) * a.table_rows + i) * row_floats;
    if (static_cast<size_t>(c) * rotation_floats + padded_rotations <= rotations_size) {
      for (int v = 0; v < a.rotation_vectors; ++v) {
        InterpolateLanes(row + v * kL, row_floats, w[0], w[1], w[2], w[3], rotations + v * kL);
      }
    } else {
      Interpolate(row, row_floats, w, rotation_floats, rotations);
    }
    const float* rest = row + padded_rotations;  // root x (forward residual), y, z, angles
    alignas(64) float near[kL];  // its first vector: the root and up to kL - 3 angles
    InterpolateLanes(rest, row_floats, w[0], w[1], w[2], w[3], near);
    root[0] = static_cast<float>(static_cast<double>(near[0]) + a.stride_m[t] * phase);
    root[1] = near[1];
    root[2] = near[2];
    const int near_angles = std::min(a.num_angles, kL - 3);
    for (int k = 0; k < near_angles; ++k) angles[k] = near[3 + k];
    if (a.num_angles > near_angles) {
      Interpolate(rest + kL, row_floats, w, a.num_angles - near_angles, angles + near_angles);
    }
  }
}

void RunBaseline(const KernelArgs& a) { RunKernelBody(a); }
void RunTableBaseline(const TableArgs& a) { RunTableBody(a); }
#if defined(GAITSPACE_CROWD_X86)
GAITSPACE_TARGET_AVX2 void RunAvx2(const KernelArgs& a) { RunKernelBody(a); }
GAITSPACE_TARGET_AVX512 void RunAvx512(const KernelArgs& a) { RunKernelBody(a); }
GAITSPACE_TARGET_AVX2 void RunTableAvx2(const TableArgs& a) { RunTableBody(a); }
GAITSPACE_TARGET_AVX512 void RunTableAvx512(const TableArgs& a) { RunTableBody(a); }
#endif

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

}  // namespace

bool CrowdPoseEvaluator::Supports(CrowdPoseKernel kernel) {
  switch (kernel) {
    case CrowdPoseKernel::kAuto:
    case CrowdPoseKernel::kBaseline:
      return true;
#if defined(GAITSPACE_CROWD_X86)
    case CrowdPoseKernel::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
             __builtin_cpu_supports("bmi2");
    case CrowdPoseKernel::kAvx512:
      return Supports(CrowdPoseKernel::kAvx2) && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl");
#endif
    default:
      return false;
  }
}

const char* CrowdPoseEvaluator::KernelName(CrowdPoseKernel kernel) {
  switch (kernel) {
    case CrowdPoseKernel::kAuto:
      return "auto";
    case CrowdPoseKernel::kBaseline:
      return "baseline";
    case CrowdPoseKernel::kAvx2:
      return "avx2";
    case CrowdPoseKernel::kAvx512:
      return "avx512";
  }
  return "?";
}

Status CrowdPoseEvaluator::SetKernel(CrowdPoseKernel kernel) {
  if (!Supports(kernel)) {
    return Error{std::string("crowd pose: this CPU (or build) cannot run the ") + KernelName(kernel) + " kernel"};
  }
  if (kernel == CrowdPoseKernel::kAuto) {
    kernel = Supports(CrowdPoseKernel::kAvx512) ? CrowdPoseKernel::kAvx512
             : Supports(CrowdPoseKernel::kAvx2) ? CrowdPoseKernel::kAvx2
                                                : CrowdPoseKernel::kBaseline;
  }
  kernel_ = kernel;
  return Status::Ok();
}

Expected<CrowdPoseEvaluator> CrowdPoseEvaluator::Create(const GaitSet& set, int num_characters) {
  if (num_characters < 1 || num_characters > kMaxCharacters) {
    return Error{"crowd pose: num_characters = " + std::to_string(num_characters) + " is outside [1, " +
                 std::to_string(kMaxCharacters) + "]"};
  }
  if (set.gaits.empty()) return Error{"crowd pose: the gait set is empty"};
  if (!set.space) return Error{"crowd pose: the gait set has no posture space"};
  const PostureSpace& space = *set.space;
  const int m = space.dimension();
  int harmonics = 1;
  for (const GaitModel& g : set.gaits) {
    if (g.mean.size() != m) {
      return Error{"crowd pose: gait '" + g.name + "' has " + std::to_string(g.mean.size()) +
                   " posture coordinates, the set's space " + std::to_string(m)};
    }
    for (const GaitComponent& c : g.components) {
      if (c.direction.size() != m || c.amplitude.size() != c.harmonics.size() || c.phase.size() != c.harmonics.size()) {
        return Error{"crowd pose: gait '" + g.name + "' has a component of the wrong size"};
      }
      for (int h : c.harmonics) {
        if (h < 1 || h > kMaxHarmonics) {
          return Error{"crowd pose: gait '" + g.name + "' has harmonic " + std::to_string(h) + ", outside [1, " +
                       std::to_string(kMaxHarmonics) + "]"};
        }
        harmonics = std::max(harmonics, h);
      }
    }
  }

  CrowdPoseEvaluator e;
  e.num_characters_ = num_characters;
  e.num_gaits_ = static_cast<int>(set.gaits.size());
  e.dimension_ = m;
  e.harmonics_ = harmonics;
  e.terms_ = 2 * harmonics + 1;
  for (const PostureBlock& b : space.blocks()) {
    switch (b.kind) {
      case PostureBlock::Kind::kRootPosition:
        e.root_position_column_ = b.column;
        break;
      case PostureBlock::Kind::kRootOrientation:
      case PostureBlock::Kind::kJointRotation: {
        Eigen::Quaterniond q(space.reference(b.joint));
        q.normalize();
        if (q.w() < 0) q.coeffs() = -q.coeffs();
        e.rotation_joints_.push_back(b.joint);
        e.rotation_columns_.push_back(b.column);
        for (double x : {q.w(), q.x(), q.y(), q.z()}) {
          e.references_.push_back(static_cast<float>(x));
          e.references_d_.push_back(x);
        }
        break;
      }
      case PostureBlock::Kind::kChannelAngle:
        e.angle_channels_.push_back(b.channel);
        e.angle_columns_.push_back(b.column);
        break;
    }
  }

  const size_t rows = static_cast<size_t>(m) * e.terms_;
  e.gait_rows_.assign(e.num_gaits_ * rows, 0.0);
  for (int g = 0; g < e.num_gaits_; ++g) {
    const GaitModel& gait = set.gaits[static_cast<size_t>(g)];
    const PostureSeries s = gait.Series().WithHarmonics(harmonics);
    if (!s.constant.allFinite() || !AllFinite(s.sine) || !AllFinite(s.cosine) || !std::isfinite(s.frequency_hz) ||
        !std::isfinite(s.speed_mps)) {
      return Error{"crowd pose: gait '" + gait.name + "' has a non-finite number"};
    }
    double* out = e.gait_rows_.data() + g * rows;
    for (int i = 0; i < m; ++i) {
      out[static_cast<size_t>(i) * e.terms_] = s.constant[i];
      for (int h = 0; h < harmonics; ++h) {
        out[static_cast<size_t>(i) * e.terms_ + 2 * h + 1] = s.sine(i, h);
        out[static_cast<size_t>(i) * e.terms_ + 2 * h + 2] = s.cosine(i, h);
      }
    }
    e.gait_frequency_hz_.push_back(s.frequency_hz);
    e.gait_speed_mps_.push_back(s.speed_mps);
    e.gait_names_.push_back(gait.name);
  }
  e.scratch_rows_.assign(rows, 0.0);
  if (Status st = e.SetKernel(CrowdPoseKernel::kAuto); !st) return Error{st.error()};

  e.table_samples_ = 128 * harmonics;
  e.table_rows_ = e.table_samples_ + 3;
  // Row: the rotations, padded to whole vectors, then root and angles, padded.
  e.row_floats_ = (4 * e.num_rotations() + kL - 1) / kL * kL + (3 + e.num_angles() + kL - 1) / kL * kL;
  e.shared_of_.assign(static_cast<size_t>(num_characters), 0);
  e.num_on_shared_ = num_characters;
  e.slot_of_.assign(static_cast<size_t>(num_characters), -1);
  // Everyone starts as the average gait (all weights 0), shared series 0.
  const std::vector<double> zeros(static_cast<size_t>(e.num_gaits_), 0.0);
  Expected<int> average = e.AddSharedWeights(zeros);
  if (!average) return Error{average.error()};
  e.frequency_hz_.assign(static_cast<size_t>(num_characters), e.shared_[0].frequency_hz);
  e.speed_mps_.assign(static_cast<size_t>(num_characters), e.shared_[0].speed_mps);
  return e;
}

Status CrowdPoseEvaluator::CheckCharacter(int character) const {
  if (character >= 0 && character < num_characters_) return Status::Ok();
  return Error{"crowd pose: character " + std::to_string(character) + " is outside [0, " +
               std::to_string(num_characters_) + ")"};
}

void CrowdPoseEvaluator::Store(int character, const double* rows, double frequency_hz, double speed_mps) {
  const size_t c = static_cast<size_t>(character);
  int slot = slot_of_[c];
  if (slot < 0) {
    if (!free_slots_.empty()) {
      slot = free_slots_.back();
      free_slots_.pop_back();
    } else {
      slot = used_slots_++;
      if (static_cast<size_t>(slot) == slot_characters_.size()) {  // a new block
        blocks_.resize(blocks_.size() + static_cast<size_t>(dimension_) * terms_);
        slot_characters_.resize(slot_characters_.size() + kL, -1);
        stride_m_.resize(stride_m_.size() + kL, 0.0);
      }
    }
    slot_of_[c] = slot;
    slot_characters_[static_cast<size_t>(slot)] = character;
    --num_on_shared_;
  }
  const size_t rows_per_block = static_cast<size_t>(dimension_) * terms_;
  Lanes* block = blocks_.data() + static_cast<size_t>(slot / kL) * rows_per_block;
  const int lane = slot % kL;
  for (size_t r = 0; r < rows_per_block; ++r) block[r].v[lane] = static_cast<float>(rows[r]);
  stride_m_[static_cast<size_t>(slot)] = speed_mps / frequency_hz;
  shared_of_[c] = -1;
  frequency_hz_[c] = frequency_hz;
  speed_mps_[c] = speed_mps;
}

void CrowdPoseEvaluator::ReleaseSlot(int character) {
  const size_t c = static_cast<size_t>(character);
  const int slot = slot_of_[c];
  if (slot < 0) return;
  slot_characters_[static_cast<size_t>(slot)] = -1;
  free_slots_.push_back(slot);
  slot_of_[c] = -1;
}

Status CrowdPoseEvaluator::CollapseWeights(std::span<const double> weights, double* frequency_hz, double* speed_mps) {
  if (weights.size() != static_cast<size_t>(num_gaits_)) {
    return Error{"crowd pose: expected " + std::to_string(num_gaits_) + " weights (one per gait of the set), got " +
                 std::to_string(weights.size())};
  }
  double sum = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i])) {
      return Error{"crowd pose: the weight of gait '" + gait_names_[i] + "' is not finite"};
    }
    sum += weights[i];
  }
  // BlendGaits' formula: gait i's coefficient is w_i + (1 - sum w) / n.
  const double avg_share = (1.0 - sum) / static_cast<double>(num_gaits_);
  const size_t rows = scratch_rows_.size();
  double* __restrict out = scratch_rows_.data();
  double frequency = 0.0, speed = 0.0;
  for (int g = 0; g < num_gaits_; ++g) {
    const double c = weights[static_cast<size_t>(g)] + avg_share;
    const double* __restrict in = gait_rows_.data() + g * rows;
    if (g == 0) {
      for (size_t r = 0; r < rows; ++r) out[r] = c * in[r];
      frequency = c * gait_frequency_hz_[0];
      speed = c * gait_speed_mps_[0];
    } else {
      for (size_t r = 0; r < rows; ++r) out[r] += c * in[r];
      frequency += c * gait_frequency_hz_[static_cast<size_t>(g)];
      speed += c * gait_speed_mps_[static_cast<size_t>(g)];
    }
  }
  if (!(frequency > 0.0) || !std::isfinite(speed)) {
    return Error{"crowd pose: the blend's stride frequency is " + std::to_string(frequency) + " Hz: not a walk"};
  }
  *frequency_hz = frequency;
  *speed_mps = speed;
  return Status::Ok();
}

Status CrowdPoseEvaluator::CopySeries(const PostureSeries& series) {
  if (series.dimension() != dimension_ || series.sine.rows() != dimension_ || series.cosine.rows() != dimension_ ||
      series.cosine.cols() != series.sine.cols()) {
    return Error{"crowd pose: the series has " + std::to_string(series.dimension()) + " coordinates, the space " +
                 std::to_string(dimension_)};
  }
  if (series.harmonics() > harmonics_) {
    return Error{"crowd pose: the series has " + std::to_string(series.harmonics()) + " harmonics, at most " +
                 std::to_string(harmonics_) + " fit"};
  }
  if (!series.constant.allFinite() || !AllFinite(series.sine) || !AllFinite(series.cosine) ||
      !std::isfinite(series.speed_mps)) {
    return Error{"crowd pose: the series has a non-finite number"};
  }
  if (!(series.frequency_hz > 0.0) || !std::isfinite(series.frequency_hz)) {
    return Error{"crowd pose: the series' stride frequency is " + std::to_string(series.frequency_hz) +
                 " Hz: not a walk"};
  }
  std::fill(scratch_rows_.begin(), scratch_rows_.end(), 0.0);
  for (int i = 0; i < dimension_; ++i) {
    double* row = scratch_rows_.data() + static_cast<size_t>(i) * terms_;
    row[0] = series.constant[i];
    for (int h = 0; h < series.harmonics(); ++h) {
      row[2 * h + 1] = series.sine(i, h);
      row[2 * h + 2] = series.cosine(i, h);
    }
  }
  return Status::Ok();
}

Status CrowdPoseEvaluator::SetWeights(int character, std::span<const double> weights) {
  if (Status st = CheckCharacter(character); !st) return st;
  double frequency = 0, speed = 0;
  if (Status st = CollapseWeights(weights, &frequency, &speed); !st) return st;
  Store(character, scratch_rows_.data(), frequency, speed);
  return Status::Ok();
}

Status CrowdPoseEvaluator::SetSeries(int character, const PostureSeries& series) {
  if (Status st = CheckCharacter(character); !st) return st;
  if (Status st = CopySeries(series); !st) return st;
  Store(character, scratch_rows_.data(), series.frequency_hz, series.speed_mps);
  return Status::Ok();
}

Expected<int> CrowdPoseEvaluator::AddSharedWeights(std::span<const double> weights) {
  double frequency = 0, speed = 0;
  if (Status st = CollapseWeights(weights, &frequency, &speed); !st) return Error{st.error()};
  return AddShared(scratch_rows_.data(), frequency, speed);
}

Expected<int> CrowdPoseEvaluator::AddSharedSeries(const PostureSeries& series) {
  if (Status st = CopySeries(series); !st) return Error{st.error()};
  return AddShared(scratch_rows_.data(), series.frequency_hz, series.speed_mps);
}

int CrowdPoseEvaluator::AddShared(const double* rows, double frequency_hz, double speed_mps) {
  const int index = num_shared();
  const size_t row_floats = static_cast<size_t>(row_floats_);
  // The table first: if it cannot grow (bad_alloc), no series is counted without one.
  tables_.resize(tables_.size() + static_cast<size_t>(table_rows_) * row_floats, 0.0f);
  shared_.push_back({frequency_hz, speed_mps});
  shared_stride_m_.push_back(speed_mps / frequency_hz);
  float* table = tables_.data() + static_cast<size_t>(index) * table_rows_ * row_floats;
  // Each sample in double: the series at its phase, exp(v) = (cos(|v|/2), sin(|v|/2)/|v| v)
  // (continuous over the phase, as the kernel's), times the reference.
  std::vector<double> basis(static_cast<size_t>(terms_));
  auto coordinate = [&](int column) {
    const double* r = rows + static_cast<size_t>(column) * terms_;
    double x = 0;
    for (int t = 0; t < terms_; ++t) x += r[t] * basis[static_cast<size_t>(t)];
    return x;
  };
  for (int k = 0; k < table_rows_; ++k) {
    const double phase = static_cast<double>(k - 1) / table_samples_;
    basis[0] = 1.0;
    for (int h = 1; h <= harmonics_; ++h) {
      basis[static_cast<size_t>(2 * h - 1)] = std::sin(2.0 * std::numbers::pi * h * phase);
      basis[static_cast<size_t>(2 * h)] = std::cos(2.0 * std::numbers::pi * h * phase);
    }
    float* out = table + static_cast<size_t>(k) * row_floats;
    for (int r = 0; r < num_rotations(); ++r) {
      const int column = rotation_columns_[static_cast<size_t>(r)];
      const Eigen::Vector3d v(coordinate(column), coordinate(column + 1), coordinate(column + 2));
      const double theta = v.norm();
      const double s = theta > 1e-8 ? std::sin(0.5 * theta) / theta : 0.5 - theta * theta / 48.0;
      const Eigen::Quaterniond e(std::cos(0.5 * theta), s * v.x(), s * v.y(), s * v.z());
      const double* ref = references_d_.data() + 4 * static_cast<size_t>(r);
      const Eigen::Quaterniond q = Eigen::Quaterniond(ref[0], ref[1], ref[2], ref[3]) * e;
      for (int i = 0; i < 4; ++i) out[4 * r + i] = static_cast<float>(i == 0 ? q.w() : q.vec()[i - 1]);
    }
    float* root = out + (4 * num_rotations() + kL - 1) / kL * kL;
    root[0] = static_cast<float>(coordinate(root_position_column_ + 1));  // forward residual
    root[1] = static_cast<float>(coordinate(root_position_column_ + 2));
    root[2] = static_cast<float>(coordinate(root_position_column_));
    for (int a = 0; a < num_angles(); ++a) root[3 + a] = static_cast<float>(coordinate(angle_columns_[static_cast<size_t>(a)]));
  }
  return index;
}

Status CrowdPoseEvaluator::UseShared(int character, int shared) {
  if (Status st = CheckCharacter(character); !st) return st;
  if (shared < 0 || shared >= num_shared()) {
    return Error{"crowd pose: shared series " + std::to_string(shared) + " is outside [0, " +
                 std::to_string(num_shared()) + ")"};
  }
  if (slot_of_[static_cast<size_t>(character)] >= 0) ++num_on_shared_;
  ReleaseSlot(character);
  const size_t c = static_cast<size_t>(character);
  shared_of_[c] = shared;
  frequency_hz_[c] = shared_[static_cast<size_t>(shared)].frequency_hz;
  speed_mps_[c] = shared_[static_cast<size_t>(shared)].speed_mps;
  return Status::Ok();
}

size_t CrowdPoseEvaluator::state_bytes() const {
  auto bytes = [](const auto& v) { return v.size() * sizeof(v[0]); };
  return bytes(shared_of_) + bytes(frequency_hz_) + bytes(speed_mps_) + bytes(slot_of_) + bytes(blocks_) +
         bytes(slot_characters_) + bytes(stride_m_) + bytes(free_slots_) + bytes(shared_) + bytes(shared_stride_m_) +
         bytes(tables_);
}

Status CrowdPoseEvaluator::Validate(std::span<const double> phases, const CrowdPoseOutput& output) const {
  const size_t n = static_cast<size_t>(num_characters_);
  auto check = [](const char* what, size_t got, size_t want, const char* layout) -> Status {
    if (got == want) return Status::Ok();
    return Error{std::string("crowd pose: ") + what + " has " + std::to_string(got) + " entries, expected " +
                 std::to_string(want) + " " + layout};
  };
  if (Status st = check("phases", phases.size(), n, "(num_characters)"); !st) return st;
  if (Status st = check("output.rotations", output.rotations.size(), n * num_rotations() * 4,
                        "(num_characters x num_rotations x 4)");
      !st) {
    return st;
  }
  if (Status st = check("output.root_positions", output.root_positions.size(), n * 3, "(num_characters x 3)"); !st) {
    return st;
  }
  return check("output.angles", output.angles.size(), n * num_angles(), "(num_characters x num_angles)");
}

Status CrowdPoseEvaluator::Evaluate(std::span<const double> phases, const CrowdPoseOutput& output) const {
  if (Status st = Validate(phases, output); !st) return st;
  std::vector<Lanes> basis(static_cast<size_t>(terms_));
  KernelArgs a;
  a.blocks = blocks_.empty() ? nullptr : blocks_.data()->v;
  a.rows_per_block = dimension_ * terms_;
  a.harmonics = harmonics_;
  a.stride_m = stride_m_.data();
  a.slot_characters = slot_characters_.data();
  a.phases = phases.data();
  a.num_blocks = static_cast<int>(slot_characters_.size() / kL);
  a.root_column = root_position_column_;
  a.rotation_columns = rotation_columns_.data();
  a.references = references_.data();
  a.num_rotations = num_rotations();
  a.angle_columns = angle_columns_.data();
  a.num_angles = num_angles();
  a.prefetch = blocks_.size() * sizeof(Lanes) > kPrefetchBytes;
  a.basis = basis.data()->v;
  std::vector<float> discard(static_cast<size_t>(num_rotations()) * 4 + 3 + static_cast<size_t>(num_angles()));
  a.discard = discard.data();
  a.rotations = output.rotations.data();
  a.root_positions = output.root_positions.data();
  a.angles = output.angles.data();
  TableArgs ta;
  ta.shared_of = shared_of_.data();
  ta.phases = phases.data();
  ta.num_characters = num_characters_;
  ta.tables = tables_.data();
  ta.stride_m = shared_stride_m_.data();
  ta.table_samples = table_samples_;
  ta.table_rows = table_rows_;
  ta.row_floats = row_floats_;
  ta.num_rotations = num_rotations();
  ta.rotation_vectors = (4 * num_rotations() + kL - 1) / kL;
  ta.num_angles = num_angles();
  ta.rotations = output.rotations.data();
  ta.root_positions = output.root_positions.data();
  ta.angles = output.angles.data();
  // Shared series first (they may write into the next character's rotations), then the own.
  switch (kernel_) {
#if defined(GAITSPACE_CROWD_X86)
    case CrowdPoseKernel::kAvx512:
      if (num_on_shared_ > 0) RunTableAvx512(ta);
      if (num_on_shared_ < num_characters_) RunAvx512(a);
      break;
    case CrowdPoseKernel::kAvx2:
      if (num_on_shared_ > 0) RunTableAvx2(ta);
      if (num_on_shared_ < num_characters_) RunAvx2(a);
      break;
#endif
    default:
      if (num_on_shared_ > 0) RunTableBaseline(ta);
      if (num_on_shared_ < num_characters_) RunBaseline(a);
      break;
  }
  return Status::Ok();
}

void CrowdPoseEvaluator::AdvancePhases(double dt, std::span<double> phases) const {
  assert(phases.size() == static_cast<size_t>(num_characters_));
  const double* f = frequency_hz_.data();
  for (size_t c = 0; c < phases.size(); ++c) phases[c] += dt * f[c];
}

}  // namespace gaitspace::gait
