#pragma once
/// The contact law on whole blocks of lanes (law_blocks) and its parts: the law of
/// contact_force written once per lane, branch-free, for the force pass's pass 2
/// (force_pass.cpp). Internal to src/dynamics, and included by force_pass.cpp alone: that file
/// is compiled with -ffp-contract=off (CMakeLists.txt), which the law's rounding relies on
/// (`fused`).
#include <cmath>

#include "dynamics/force_pass.hpp"
#include "dynamics/force_pass_parts.hpp"

namespace superdem::law_lanes {

using force_pass_parts::mirrored_levers;
using force_pass_parts::SameSpheres;

/// a b + c: one fused multiply-add where the CPU has them, else a product and a sum. The law
/// writes each of its fused operations so (the file is compiled with -ffp-contract=off, which
/// keeps the compiler from fusing others): then its rounding is the same on every path and in
/// every lane of a group, which the compiler's own choice of which product to fuse was not.
[[gnu::always_inline]] inline double fused(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

/// The lanes' values that the two halves of law_blocks share (locals: with the lanes' loops
/// unrolled into whole vectors, they stay in registers).
struct alignas(64) LawStage {
  alignas(64) double nx[lanes], ny[lanes], nz[lanes], overlap[lanes];
  alignas(64) double lix[lanes], liy[lanes], liz[lanes], ljx[lanes], ljy[lanes], ljz[lanes];
  alignas(64) double fn[lanes], sx[lanes], sy[lanes], sz[lanes], dmx[lanes], dmy[lanes], dmz[lanes];
  alignas(64) double s0_squared[lanes];  // the spring's squared length before its projection
  alignas(64) double ftx[lanes], fty[lanes], ftz[lanes], force_squared[lanes], cap[lanes];
  alignas(64) double r[lanes], inv_r[lanes];  // the distance and its inverse (inverse_sqrt)
};

#ifdef __AVX512F__
/// 1/sqrt(x) on eight lanes without the divider: the 14-bit estimate and two Newton steps,
/// y (3/2 - x/2 y^2), each squaring the relative error (2^-14, 2^-27, then rounding). Not the
/// correctly rounded value: at most 4.2e-16 from 1/sqrt(x) over 3.2e7 random x from 5e-4 to
/// 8e3 (it differs in 43% of them), and the distance x y likewise. A square root and a
/// division of eight doubles cost more: leaving them out made the dense spheres' kernel 3%
/// faster (README, "Benchmarks").
[[gnu::always_inline]] inline __m512d inverse_sqrt(__m512d x) {
  const __m512d half_x = _mm512_mul_pd(_mm512_set1_pd(0.5), x), three_halves = _mm512_set1_pd(1.5);
  __m512d y = _mm512_rsqrt14_pd(x);
  y = _mm512_mul_pd(y, _mm512_fnmadd_pd(half_x, _mm512_mul_pd(y, y), three_halves));
  y = _mm512_mul_pd(y, _mm512_fnmadd_pd(half_x, _mm512_mul_pd(y, y), three_halves));
  return y;
}
#endif

/// law_blocks' second half on lane l: the Coulomb cap (MaySlide), then the outputs. Without
/// MaySlide the cap's square root and division are left out, which is exact where the lane does
/// not slide: its scale would be 1 (x * 1.0 is x) and its spring would stay.
/// Lean: a step's pass, whose sums read only the force, the torques and the spring; the normal,
/// lever, overlap and normal force (for totals and records) are not stored, nor tj when
/// Mirrored (mirrored_levers: the sums add ti instead). The stores of whole vectors bound the law, and
/// these were eleven of its twenty a lane.
template <bool MaySlide, bool Lean = false, bool Mirrored = false>
[[gnu::always_inline]] inline void law_outputs(LawBlock& b, const LawStage& g, int l, double inv_kt,
                                               double radius) {
  double sx = g.sx[l], sy = g.sy[l], sz = g.sz[l];
  double ftx = g.ftx[l], fty = g.fty[l], ftz = g.ftz[l];
  if constexpr (MaySlide) {
    const double dmx = g.dmx[l], dmy = g.dmy[l], dmz = g.dmz[l];
    const bool spring_nonzero = g.s0_squared[l] != 0.0;
    const double force_squared = g.force_squared[l], cap = g.cap[l];
    const bool sliding = force_squared > cap * cap;
    // On the sliding lanes force_squared > 0, so the ratio is finite there; elsewhere it is
    // computed from 1 and not used.
    const double ratio = cap / std::sqrt(sliding ? force_squared : 1.0);
    const double scale = sliding ? (spring_nonzero ? ratio : 0.0) : 1.0;
    const bool reset = sliding && spring_nonzero;
    const double tx = dmx * inv_kt, ty = dmy * inv_kt, tz = dmz * inv_kt;
    sx = reset ? fused(ratio, sx + tx, -tx) : sx;
    sy = reset ? fused(ratio, sy + ty, -ty) : sy;
    sz = reset ? fused(ratio, sz + tz, -tz) : sz;
    ftx *= scale, fty *= scale, ftz *= scale;
  }
  const double nx = g.nx[l], ny = g.ny[l], nz = g.nz[l], fn = g.fn[l];
  // (Mirrored: the lever is -R n, recomputed by law_blocks' own operation rather than kept.)
  const double lix = Mirrored ? fused(-radius, nx, 0.0) : g.lix[l];
  const double liy = Mirrored ? fused(-radius, ny, 0.0) : g.liy[l];
  const double liz = Mirrored ? fused(-radius, nz, 0.0) : g.liz[l];
  const double ljx = Mirrored ? fused(radius, nx, 0.0) : g.ljx[l];
  const double ljy = Mirrored ? fused(radius, ny, 0.0) : g.ljy[l];
  const double ljz = Mirrored ? fused(radius, nz, 0.0) : g.ljz[l];
  const double fx = fused(fn, nx, ftx), fy = fused(fn, ny, fty), fz = fused(fn, nz, ftz);
  b.f_x[l] = fx, b.f_y[l] = fy, b.f_z[l] = fz;
  b.ti_x[l] = fused(liy, fz, -(liz * fy)), b.ti_y[l] = fused(liz, fx, -(lix * fz));
  b.ti_z[l] = fused(lix, fy, -(liy * fx));
  b.s_x[l] = sx, b.s_y[l] = sy, b.s_z[l] = sz;
  if constexpr (!(Lean && Mirrored)) {
    b.tj_x[l] = fused(ljy, fz, -(ljz * fy)), b.tj_y[l] = fused(ljz, fx, -(ljx * fz));
    b.tj_z[l] = fused(ljx, fy, -(ljy * fx));
  }
  if constexpr (Lean) return;
  b.n_x[l] = nx, b.n_y[l] = ny, b.n_z[l] = nz;
  b.li_x[l] = lix, b.li_y[l] = liy, b.li_z[l] = liz;
  b.overlap[l] = g.overlap[l];
  b.normal_force[l] = fn;
}

/// The contact law of contact_force on each lane of law_group LawBlocks: the arithmetic of
/// normal_force_magnitude and tangential_force written once per lane, branch-free (the Coulomb
/// cap is a select), so that the compiler evaluates the lanes as one vector. The selects are
/// exact: they pick one of two finite values. SkipCap: the cap is left out of a block where no
/// lane slides (law_outputs); returns how many blocks had a lane that did (all without SkipCap).
///
/// law_group blocks at once: a block's law is one long chain of dependent operations (the
/// inverse square root, the normal, the relative velocity, the forces, the cap), and the
/// processor's window of instructions in flight holds about one block's gathers, law and sums.
/// The blocks' lanes are independent, so their operations interleaved let it overlap the
/// chains: the sheared spheres' step about 9% faster (README, "Benchmarks"). A lane's rounding does
/// not depend on its block's place in the group, nor on the path, because every fused
/// multiply-add is written out (fused) and the compiler fuses no other.
///
/// Centred: every sphere sits at its body's centre (SphereFrames::all_centred), so the sphere
/// offsets are zeros, not gathered; the arithmetic with literal zeros is the same, bit for bit.
/// Uniform: moreover there is one shape, so every radius and every m_eff is the same number
/// (`same`), not gathered either.
template <bool ContactPoint, bool Update, bool Centred, bool Uniform, bool SkipCap, bool Lean = false>
[[gnu::always_inline]] inline int law_blocks(LawBlock* const* blocks, const ContactParameters& p, double dt,
                                             const SameSpheres& same) {
  constexpr bool Mirrored = mirrored_levers(Uniform, ContactPoint);
  const double kn = p.kn, kt = p.kt, gn = p.gamma_n, gt = p.gamma_t, mu = p.mu, inv_kt = 1.0 / p.kt;
  constexpr int N = law_group;
  LawStage stages[N];
  // The lanes' distances and their inverses from one inverse_sqrt of whole vectors (the centres'
  // difference is computed again in the loop below, by the same operations: keeping it from
  // here made the s = 3 clumps' step 1-4% slower).
#ifdef __AVX512F__
  constexpr bool vector_inverse = true;
#pragma GCC unroll 4
  for (int k = 0; k < N; ++k) {
    const LawBlock& b = *blocks[k];
    LawStage& g = stages[k];
#pragma GCC ivdep
    for (int l = 0; l < lanes; ++l) {
      const double ax = Centred ? 0.0 : b.a_x[l], ay = Centred ? 0.0 : b.a_y[l], az = Centred ? 0.0 : b.a_z[l];
      const double bx = Centred ? 0.0 : b.b_x[l], by = Centred ? 0.0 : b.b_y[l], bz = Centred ? 0.0 : b.b_z[l];
      const double dx = b.branch_x[l] + ax - bx, dy = b.branch_y[l] + ay - by, dz = b.branch_z[l] + az - bz;
      g.r[l] = fused(dz, dz, fused(dy, dy, dx * dx));
    }
    const __m512d r2 = _mm512_load_pd(g.r), inv_r = inverse_sqrt(r2);
    _mm512_store_pd(g.inv_r, inv_r), _mm512_store_pd(g.r, _mm512_mul_pd(r2, inv_r));
  }
#else
  constexpr bool vector_inverse = false;
#endif
#pragma GCC ivdep
  for (int l = 0; l < lanes; ++l) {
#pragma GCC unroll 4
    for (int k = 0; k < N; ++k) {
      const LawBlock& b = *blocks[k];
      LawStage& g = stages[k];
      const double ax = Centred ? 0.0 : b.a_x[l], ay = Centred ? 0.0 : b.a_y[l], az = Centred ? 0.0 : b.a_z[l];
      const double bx = Centred ? 0.0 : b.b_x[l], by = Centred ? 0.0 : b.b_y[l], bz = Centred ? 0.0 : b.b_z[l];
      const double ar = Uniform ? same.radius : b.a_r[l], br = Uniform ? same.radius : b.b_r[l];
      // Sphere centres' difference (i minus j), distance, normal from j to i, overlap.
      const double dx = b.branch_x[l] + ax - bx;
      const double dy = b.branch_y[l] + ay - by;
      const double dz = b.branch_z[l] + az - bz;
      const double r = vector_inverse ? g.r[l] : std::sqrt(fused(dz, dz, fused(dy, dy, dx * dx)));
      const double inv_r = vector_inverse ? g.inv_r[l] : 1.0 / r;
      const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
      const double overlap = ar + br - r;
      // Levers from each body's centre to where the force acts.
      double lix, liy, liz, ljx, ljy, ljz;
      if constexpr (ContactPoint) {
        const double reach = fused(-0.5, overlap, ar);
        lix = fused(-reach, nx, ax), liy = fused(-reach, ny, ay), liz = fused(-reach, nz, az);
        ljx = lix + b.branch_x[l], ljy = liy + b.branch_y[l], ljz = liz + b.branch_z[l];
      } else {
        lix = fused(-ar, nx, ax), liy = fused(-ar, ny, ay), liz = fused(-ar, nz, az);
        ljx = fused(br, nx, bx), ljy = fused(br, ny, by), ljz = fused(br, nz, bz);
      }
      // Relative velocity at the contact: v_i + w_i x l_i - (v_j + image) - w_j x l_j.
      const double wix = b.wi_x[l], wiy = b.wi_y[l], wiz = b.wi_z[l];
      const double wjx = b.wj_x[l], wjy = b.wj_y[l], wjz = b.wj_z[l];
      const double vx = b.v_x[l] + fused(wiy, liz, -(wiz * liy)) - fused(wjy, ljz, -(wjz * ljy));
      const double vy = b.v_y[l] + fused(wiz, lix, -(wix * liz)) - fused(wjz, ljx, -(wjx * ljz));
      const double vz = b.v_z[l] + fused(wix, liy, -(wiy * lix)) - fused(wjx, ljy, -(wjy * ljx));
      const double vn = fused(vz, nz, fused(vy, ny, vx * nx));
      const double vtx = fused(-vn, nx, vx), vty = fused(-vn, ny, vy), vtz = fused(-vn, nz, vz);
      const double m = Uniform ? same.m_eff : b.m_eff[l];
      const double fn = fused(kn, overlap, -(m * gn * vn));
      // Tangential spring (tangential_force); whether it is zero is asked before the projection.
      double sx = b.s_x[l], sy = b.s_y[l], sz = b.s_z[l];
      if constexpr (Update) {
        sx = fused(vtx, dt, sx), sy = fused(vty, dt, sy), sz = fused(vtz, dt, sz);
      }
      g.s0_squared[l] = fused(sz, sz, fused(sy, sy, sx * sx));
      if constexpr (Update) {
        const double sn = fused(sz, nz, fused(sy, ny, sx * nx));
        sx = fused(-sn, nx, sx), sy = fused(-sn, ny, sy), sz = fused(-sn, nz, sz);
      }
      const double dmx = m * gt * vtx, dmy = m * gt * vty, dmz = m * gt * vtz;
      const double ftx = -fused(kt, sx, dmx), fty = -fused(kt, sy, dmy), ftz = -fused(kt, sz, dmz);
      g.force_squared[l] = fused(ftz, ftz, fused(fty, fty, ftx * ftx));
      g.cap[l] = mu * std::abs(fn);
      g.nx[l] = nx, g.ny[l] = ny, g.nz[l] = nz;
      if constexpr (!Lean) g.overlap[l] = overlap;
      if constexpr (!Mirrored) {
        g.lix[l] = lix, g.liy[l] = liy, g.liz[l] = liz, g.ljx[l] = ljx, g.ljy[l] = ljy, g.ljz[l] = ljz;
      }
      g.fn[l] = fn, g.sx[l] = sx, g.sy[l] = sy, g.sz[l] = sz, g.dmx[l] = dmx, g.dmy[l] = dmy, g.dmz[l] = dmz;
      g.ftx[l] = ftx, g.fty[l] = fty, g.ftz[l] = ftz;
    }
  }
  if constexpr (!SkipCap) {
#pragma GCC ivdep
    for (int l = 0; l < lanes; ++l) {
#pragma GCC unroll 4
      for (int k = 0; k < N; ++k) law_outputs<true, Lean, Mirrored>(*blocks[k], stages[k], l, inv_kt, same.radius);
    }
    return N;
  } else {
    int sliding_blocks = 0;
#pragma GCC unroll 4
    for (int k = 0; k < N; ++k) {
      LawBlock& b = *blocks[k];
      LawStage& g = stages[k];
#ifdef __AVX512F__
      // (One compare of whole vectors: the compiler made the lanes' loop eight scalar ones.)
      const __m512d cap = _mm512_load_pd(g.cap);
      const bool any_sliding =
          _mm512_cmp_pd_mask(_mm512_load_pd(g.force_squared), _mm512_mul_pd(cap, cap), _CMP_GT_OQ) != 0;
#else
      bool any_sliding = false;
      for (int l = 0; l < lanes; ++l) any_sliding |= g.force_squared[l] > g.cap[l] * g.cap[l];
#endif
      if (any_sliding) {
#pragma GCC ivdep
        for (int l = 0; l < lanes; ++l) law_outputs<true, Lean, Mirrored>(b, g, l, inv_kt, same.radius);
      } else {
#pragma GCC ivdep
        for (int l = 0; l < lanes; ++l) law_outputs<false, Lean, Mirrored>(b, g, l, inv_kt, same.radius);
      }
      sliding_blocks += any_sliding;
    }
    return sliding_blocks;
  }
}

}  // namespace superdem::law_lanes
