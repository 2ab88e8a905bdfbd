#pragma once
/// What the force pass's two files share (force_pass.cpp: the contact law and pass 2;
/// touching.cpp: pass 1, find_touching): the AVX-512 row moves and the uniform spheres' numbers.
/// Internal to src/dynamics.
#include "dynamics/force_pass.hpp"

#ifdef __AVX512F__
#include <immintrin.h>
// (GCC 12's masked AVX-512 builtins take an undefined vector as their pass-through operand,
// which -Wmaybe-uninitialized reports at every use: a known false report. The rows' moves use
// them, and so does the law's inverse_sqrt in every AVX-512 build, the scalar gather's too.)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__) && !defined(SUPERDEM_SCALAR_GATHER)
#define SUPERDEM_LANE_ROWS 1
#endif

namespace superdem::force_pass_parts {

#ifdef SUPERDEM_LANE_ROWS
/// The gather and scatter of the force pass moved as whole rows: a lane's vector (x, y, z) is
/// one masked load or store of four doubles, and eight such rows become the LawBlock's x, y, z
/// lane arrays (and back) by shuffles, instead of one scalar load and one scalar store per
/// double. The values moved are the same and every sum is the same scalar operation, in the
/// same order, so no bit of a result changes; about half of the memory operations per
/// contact go (they bound the kernel: README, "Benchmarks").
namespace lane_rows {

inline constexpr __mmask8 xyz = 0x7;

inline __m256d load(const Vec3& v) { return _mm256_maskz_loadu_pd(xyz, v.data()); }
/// Zero where `keep` is false (a spring that restarts), without reading.
inline __m256d load_or_zero(const Vec3& v, bool keep) { return _mm256_maskz_loadu_pd(keep ? xyz : 0, v.data()); }
inline void store(Vec3& v, __m256d r) { _mm256_mask_storeu_pd(v.data(), xyz, r); }
inline void add(Vec3& v, __m256d r) { store(v, _mm256_add_pd(load(v), r)); }
inline void subtract(Vec3& v, __m256d r) { store(v, _mm256_sub_pd(load(v), r)); }

struct Lanes {
  __m512d x, y, z, w;  // w: the rows' fourth doubles
};

/// Eight rows (x, y, z, w) to lane vectors.
inline Lanes to_lanes(const __m256d (&r)[lanes]) {
  const __m512i xy = _mm512_set_epi64(13, 9, 5, 1, 12, 8, 4, 0);   // x0 x1 x2 x3 y0 y1 y2 y3 of two pairs
  const __m512i zw = _mm512_set_epi64(15, 11, 7, 3, 14, 10, 6, 2);  // z0 .. z3 w0 .. w3
  const __m512d r01 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[0]), r[1], 1);
  const __m512d r23 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[2]), r[3], 1);
  const __m512d r45 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[4]), r[5], 1);
  const __m512d r67 = _mm512_insertf64x4(_mm512_castpd256_pd512(r[6]), r[7], 1);
  const __m512d xy_lo = _mm512_permutex2var_pd(r01, xy, r23), zw_lo = _mm512_permutex2var_pd(r01, zw, r23);
  const __m512d xy_hi = _mm512_permutex2var_pd(r45, xy, r67), zw_hi = _mm512_permutex2var_pd(r45, zw, r67);
  return {_mm512_shuffle_f64x2(xy_lo, xy_hi, 0x44), _mm512_shuffle_f64x2(xy_lo, xy_hi, 0xEE),
          _mm512_shuffle_f64x2(zw_lo, zw_hi, 0x44), _mm512_shuffle_f64x2(zw_lo, zw_hi, 0xEE)};
}

/// Stores lane vectors into the LawBlock's arrays.
inline void store_lanes(const Lanes& v, double* x, double* y, double* z) {
  _mm512_store_pd(x, v.x), _mm512_store_pd(y, v.y), _mm512_store_pd(z, v.z);
}

/// Lane vectors x, y, z to eight rows (x, y, z, unspecified).
inline void to_rows(const double* x, const double* y, const double* z, __m256d (&r)[lanes]) {
  const __m512d vx = _mm512_load_pd(x), vy = _mm512_load_pd(y), vz = _mm512_load_pd(z);
  const __m512i even = _mm512_set_epi64(9, 9, 5, 1, 8, 8, 4, 0);    // rows 0 and 1 of a quarter
  const __m512i odd = _mm512_set_epi64(11, 11, 7, 3, 10, 10, 6, 2);  // rows 2 and 3
  const __m512d xy_lo = _mm512_shuffle_f64x2(vx, vy, 0x44), xy_hi = _mm512_shuffle_f64x2(vx, vy, 0xEE);
  const __m512d z_lo = _mm512_shuffle_f64x2(vz, vz, 0x44), z_hi = _mm512_shuffle_f64x2(vz, vz, 0xEE);
  const __m512d r01 = _mm512_permutex2var_pd(xy_lo, even, z_lo), r23 = _mm512_permutex2var_pd(xy_lo, odd, z_lo);
  const __m512d r45 = _mm512_permutex2var_pd(xy_hi, even, z_hi), r67 = _mm512_permutex2var_pd(xy_hi, odd, z_hi);
  r[0] = _mm512_castpd512_pd256(r01), r[1] = _mm512_extractf64x4_pd(r01, 1);
  r[2] = _mm512_castpd512_pd256(r23), r[3] = _mm512_extractf64x4_pd(r23, 1);
  r[4] = _mm512_castpd512_pd256(r45), r[5] = _mm512_extractf64x4_pd(r45, 1);
  r[6] = _mm512_castpd512_pd256(r67), r[7] = _mm512_extractf64x4_pd(r67, 1);
}

/// Rows of four doubles (x, y, z, unused) to `n` Vec3 (x, y, z): eight rows, four vectors,
/// become three vectors by three permutes (the values moved, not changed).
/// Zeroes the rows as it goes (Zero): the next pass's sums then start from them without a fill
/// of their own, on lines this copy has just brought in.
template <bool Zero = false>
inline void rows_to_vec3(double* rows, double* out, std::size_t n) {
  const __m512i first = _mm512_set_epi64(9, 8, 6, 5, 4, 2, 1, 0);      // r0 xyz, r1 xyz, r2 xy
  const __m512i second = _mm512_set_epi64(12, 10, 9, 8, 6, 5, 4, 2);   // r2 z, r3 xyz, r4 xyz, r5 x
  const __m512i third = _mm512_set_epi64(14, 13, 12, 10, 9, 8, 6, 5);  // r5 yz, r6 xyz, r7 xyz
  std::size_t b = 0;
  for (; b + 8 <= n; b += 8, rows += 32, out += 24) {
    const __m512d r01 = _mm512_loadu_pd(rows), r23 = _mm512_loadu_pd(rows + 8);
    const __m512d r45 = _mm512_loadu_pd(rows + 16), r67 = _mm512_loadu_pd(rows + 24);
    _mm512_storeu_pd(out, _mm512_permutex2var_pd(r01, first, r23));
    _mm512_storeu_pd(out + 8, _mm512_permutex2var_pd(r23, second, r45));
    _mm512_storeu_pd(out + 16, _mm512_permutex2var_pd(r45, third, r67));
    if constexpr (Zero) {
      for (int k = 0; k < 32; k += 8) _mm512_storeu_pd(rows + k, _mm512_setzero_pd());
    }
  }
  for (; b < n; ++b, rows += 4, out += 3) {
    out[0] = rows[0], out[1] = rows[1], out[2] = rows[2];
    if constexpr (Zero) rows[0] = rows[1] = rows[2] = rows[3] = 0.0;
  }
}

}  // namespace lane_rows
#endif

/// The radius and m_eff shared by every pair of a one-shape system of centred spheres.
struct SameSpheres {
  double radius = 0.0, m_eff = 0.0;
};

/// Whether every sphere is at its body's centre and of one shape (law_blocks' Uniform).
inline bool uniform_spheres(const SystemState& state, const SphereFrames& frames) {
  return frames.all_centred && state.shapes.size() == 1;
}
/// Whether a pair's levers are l_j = -l_i exactly: centred spheres of one radius (Uniform) with the
/// force at the sphere radius, R n and 0 - R n (or +0 both where R n is zero). Then the torque on
/// j is minus the torque on i save for the sign of a zero: the law need not keep l_j nor output
/// tj (law_blocks), and the sums add ti where they would subtract tj (compute_forces; a body's
/// torque sum is never -0: it starts at +0, and x - x is +0, so the bits are the same).
constexpr bool mirrored_levers(bool uniform, bool contact_point) { return uniform && !contact_point; }
inline SameSpheres same_spheres(const SystemState& state) {
  const Shape& shape = state.shapes[0];
  return {shape.spheres[0].radius, effective_mass(shape.mass(), shape.mass())};
}

}  // namespace superdem::force_pass_parts
