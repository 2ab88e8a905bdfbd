#include "dynamics/force_pass.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/force_pass_parts.hpp"
#include "dynamics/law_blocks.hpp"

namespace superdem {

using namespace force_pass_parts;
using law_lanes::law_blocks;

namespace {

/// The contact law applied to one touching pair; returns the force on i. The levers are the
/// vectors from each body's centre to where the force acts.
struct PairGeometry {
  Vec3 normal;     // from j to i
  double overlap;  // > 0
  Vec3 lever_i, lever_j;
};

[[gnu::always_inline]] inline Vec3 contact_force(const ContactParameters& p, const PairGeometry& g,
                                                 const Vec3& v_i, const Vec3& w_i, const Vec3& v_j,
                                                 const Vec3& image_velocity, const Vec3& w_j, double m_eff,
                                                 Vec3& spring, double dt, bool update, double& normal_force) {
  const Vec3 v_rel = v_i + w_i.cross(g.lever_i) - (v_j + image_velocity) - w_j.cross(g.lever_j);
  const double v_n = v_rel.dot(g.normal);
  const Vec3 v_t = v_rel - v_n * g.normal;
  normal_force = normal_force_magnitude(p, g.overlap, m_eff, v_n);
  const TangentialResult t = tangential_force(p, spring, v_t, g.normal, m_eff, normal_force, dt, update);
  spring = t.spring;
  return normal_force * g.normal + t.force;
}


}  // namespace

ContactTotals compute_forces(SystemState& state, const SphereFrames& frames, ContactList& list,
                             WallContacts& wall_contacts, const ContactParameters& params, double dt,
                             std::int64_t evaluation, ForcePassOptions options, ForceScratch& scratch) {
  const bool observe = options.observe;
  const bool update = options.update_springs;
  const std::vector<char>* owned = options.owned;
  Bodies& bodies = state.bodies;
  const Box& box = state.box;
  ForcedBodies* forced = options.forced;
  ContactTotals totals;
  totals.wall_force.assign(state.walls.size(), Vec3::Zero());
  const bool contact_point = params.lever_arm == LeverArm::contact_point;

  // Pass 1: which candidates touch, and the body pairs' branch vectors (find_touching).
  const std::size_t n_hit = find_touching(state, frames, list, evaluation, scratch);
  // Uniform spheres (centred, one shape): one radius and one m_eff, computed as the list does.
  const bool uniform = uniform_spheres(state, frames);
  // A step's pass 2 sums the forces and torques in rows of four doubles when there are about as
  // many contacts as bodies or more (RowSums: the rows' zeros and their copy into the bodies
  // cost about 0.4 ns a body, and save about 0.7 ns a contact); else in the bodies' own rows.
  // (Without totals and records, pass 2's sums read only the forces, the torques and the
  // springs: the lane rows' sums below, and law_outputs' Lean when the springs advance too.)
#ifdef SUPERDEM_LANE_ROWS
  const bool sums_only = !observe && !options.records;
  const bool row_sums = sums_only && n_hit >= bodies.size();
  const bool lean = sums_only && update;
#else
  [[maybe_unused]] constexpr bool sums_only = false, row_sums = false, lean = false;
#endif
  // The bodies' sums start at zero (flat arrays of doubles: whole-vector stores; or, when few
  // bodies were forced, those), unless the row sums will write every body after the pairs.
  if (!row_sums && forced && !forced->all) {
    for (const std::int32_t b : forced->slots) bodies.force[b].setZero(), bodies.torque[b].setZero();
  } else if (!row_sums) {
    std::fill_n(bodies.force.data()->data(), 3 * bodies.size(), 0.0);
    std::fill_n(bodies.torque.data()->data(), 3 * bodies.size(), 0.0);
  }
  std::vector<Vec3>& branch = scratch.branch;
  const std::vector<Vec3>& image_velocity = scratch.image_velocity;
  const std::vector<std::int32_t>& touching = scratch.touching;
  [[maybe_unused]] const std::int32_t* hit = touching.data();  // (the rows' gather)
  const bool sheared = box.tilt_xy_rate != 0.0;
  const SphereOffset* offset = frames.offset.data();
  // Pass 2 for spheres anywhere in their bodies, or all at their centres (Centred: the offsets
  // are zeros and only the radii are read; law_blocks), or Uniform (above).
  const SameSpheres same = uniform ? same_spheres(state) : SameSpheres{};
  // Whether the law may leave the Coulomb cap (its square root and division) out of the blocks
  // where no lane slides (law_blocks' SkipCap): only when at most an eighth of the blocks slid
  // in the last pass that tried it, every 256 passes otherwise. Where blocks slide
  // unpredictably the branch is mispredicted, and costs more than the cap it saves (a sheared
  // flow with half its blocks sliding ran 3% slower; the dense spheres, with 2%, 8% faster).
  // Both ways give the same bits, so the choice, which is not checkpointed, changes no result.
  const bool skip_cap = 8 * scratch.sliding_blocks <= scratch.blocks;
  // Compacted: one sphere per body, the scan's touch_* arrays (find_touching; only when Uniform).
  const auto passes = [&]<bool Centred, bool Uniform, bool SkipCap, bool Compacted, bool RowSums = false>() {
    // Pass 2: the contact law on the touching pairs, in list order, `lanes` at a time: gathered
    // into a LawBlock, evaluated lane-wise (law_blocks: the same arithmetic for every lane, so a
    // contact's force does not depend on its place in the list), then added to the bodies in list
    // order. A short last block repeats its last contact and drops the copies. The blocks go
    // law_group at a time (law_blocks).
    std::int32_t last_pair = -1;
    std::size_t sliding_blocks = 0;
    LawBlock* group[law_group];
    for (int k = 0; k < law_group; ++k) group[k] = &scratch.group[k];
    const auto law = [&]<bool Skip>() __attribute__((always_inline)) {
      if (contact_point) {
        if (lean) return law_blocks<true, true, Centred, Uniform, Skip, true>(group, params, dt, same);
        return update ? law_blocks<true, true, Centred, Uniform, Skip>(group, params, dt, same)
                      : law_blocks<true, false, Centred, Uniform, Skip>(group, params, dt, same);
      }
      if (lean) return law_blocks<false, true, Centred, Uniform, Skip, true>(group, params, dt, same);
      return update ? law_blocks<false, true, Centred, Uniform, Skip>(group, params, dt, same)
                    : law_blocks<false, false, Centred, Uniform, Skip>(group, params, dt, same);
    };
    const double* const touch_x = scratch.touch_x.data();
    const double* const touch_y = scratch.touch_y.data();
    const double* const touch_z = scratch.touch_z.data();
#ifdef SUPERDEM_LANE_ROWS
    const double* const touch_jump = scratch.touch_jump.data();
    const std::int32_t* const touch_i = scratch.touch_i.data();
    const std::int32_t* const touch_j = scratch.touch_j.data();
    const std::int32_t* const touch_keep = scratch.touch_keep.data();
#endif
#ifdef SUPERDEM_LANE_ROWS
    // RowSums: the sums in rows of four (ForceScratch::row_sums), forces then torques, copied
    // into the bodies after the pairs.
    double* sums = nullptr;
    const std::size_t n_bodies = bodies.size();
    if (RowSums) {
      // (The rows are zero after each pass's copy; zeroed here only when they were resized.)
      if (scratch.row_sums.size() != 8 * n_bodies + 8) {
        scratch.row_sums.assign(8 * n_bodies + 8, 0.0);
      }
      sums = scratch.row_sums.data();
      sums += (64 - reinterpret_cast<std::uintptr_t>(sums) % 64) % 64 / sizeof(double);
    }
    double* const force_rows = sums;
    double* const torque_rows = sums ? sums + 4 * n_bodies : nullptr;
#endif
    // A block's candidates, body pairs, body slots and springs' restarts, lane by lane.
    struct BlockIndex {
      std::int32_t cand[lanes], pair[lanes], body_i[lanes], body_j[lanes];
      bool keep[lanes];
    };
    // Gathers a block's inputs: the touching pairs start .. start + used - 1, padded.
    const auto fill = [&](LawBlock& block, std::size_t start, int used, BlockIndex& ix) __attribute__((always_inline)) {
      (void)ix;
#ifdef SUPERDEM_LANE_ROWS
      // Whole rows (lane_rows): first the indices and the springs' restarts, lane by lane.
      // (The arrays' data pointers are held here: through the stores into the block and the
      // bodies, the compiler could not know that the vectors' own pointers stay put.)
      const std::int32_t* const pair_of = list.pair_of.data();
      const BodyPair* const body_pairs = list.body_pairs.data();
      std::int64_t* const last_touch = list.last_touch.data();
      std::int32_t(&cand)[lanes] = ix.cand;
      std::int32_t(&pair)[lanes] = ix.pair;
      std::int32_t(&body_i)[lanes] = ix.body_i;
      std::int32_t(&body_j)[lanes] = ix.body_j;
      bool(&keep)[lanes] = ix.keep;
      if constexpr (Compacted) {
        // One sphere per body: the scan wrote the lanes' candidates, body slots and restarts in
        // touching order, padded, and marked the touches (find_touching): whole-vector copies.
        const auto copy = [&](std::int32_t* to, const std::int32_t* from) {
          const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(from));
          _mm256_storeu_si256(reinterpret_cast<__m256i*>(to), v);
        };
        copy(cand, hit + start), copy(body_i, touch_i + start), copy(body_j, touch_j + start);
        const __m256i k = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(touch_keep + start));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(keep), _mm256_cvtepi32_epi8(k));  // (1 or 0: bools)
      } else {
        for (int l = 0; l < lanes; ++l) {
          const std::int32_t c = hit[start + static_cast<std::size_t>(std::min(l, used - 1))];
          cand[l] = c;
          const std::int32_t p = pair_of[c];
          const BodyPair& bp = body_pairs[p];
          pair[l] = p, body_i[l] = bp.i, body_j[l] = bp.j;
          if constexpr (!Uniform) block.m_eff[l] = list.pair_m_eff[p];
          if constexpr (Centred && !Uniform) {
            block.a_r[l] = offset[list.sphere_a[c]].radius, block.b_r[l] = offset[list.sphere_b[c]].radius;
          }
          // (A spring that did not touch at the previous evaluation restarts from zero; the
          // copies padding a short last block see their contact as touched now, and are dropped.)
          keep[l] = last_touch[c] == evaluation - 1;
          if (l < used) last_touch[c] = evaluation;
        }
      }
      {
        using namespace lane_rows;
        __m256d row[lanes];
        const auto gather = [&](auto row_of) {
          for (int l = 0; l < lanes; ++l) row[l] = row_of(l);
          return to_lanes(row);
        };
        const Vec3* const velocity = bodies.velocity.data();
        const Vec3* const omega = frames.angular_velocity.data();
        const Vec3* const spring = list.spring.data();
        const Vec3* const branches = branch.data();
        const Vec3* const jumps = image_velocity.data();
        if (Compacted) {
          _mm512_store_pd(block.branch_x, _mm512_loadu_pd(touch_x + start));
          _mm512_store_pd(block.branch_y, _mm512_loadu_pd(touch_y + start));
          _mm512_store_pd(block.branch_z, _mm512_loadu_pd(touch_z + start));
        } else {
          const Lanes d = gather([&](int l) { return load(branches[pair[l]]); });
          store_lanes(d, block.branch_x, block.branch_y, block.branch_z);
        }
        if constexpr (!Centred) {
          const Lanes a = gather([&](int l) { return _mm256_load_pd(&offset[list.sphere_a[cand[l]]].x); });
          store_lanes(a, block.a_x, block.a_y, block.a_z);
          _mm512_store_pd(block.a_r, a.w);
          const Lanes b = gather([&](int l) { return _mm256_load_pd(&offset[list.sphere_b[cand[l]]].x); });
          store_lanes(b, block.b_x, block.b_y, block.b_z);
          _mm512_store_pd(block.b_r, b.w);
        }
        const Lanes vi = gather([&](int l) { return load(velocity[body_i[l]]); });
        Lanes vj = gather([&](int l) { return load(velocity[body_j[l]]); });
        if (sheared) {
          // (The jump is (x, 0, 0): its y and z are added as zeros, as the rows' are.)
          const Lanes jump = Compacted ? Lanes{_mm512_loadu_pd(touch_jump + start), _mm512_setzero_pd(),
                                               _mm512_setzero_pd(), _mm512_setzero_pd()}
                                       : gather([&](int l) { return load(jumps[pair[l]]); });
          vj.x = _mm512_add_pd(vj.x, jump.x), vj.y = _mm512_add_pd(vj.y, jump.y), vj.z = _mm512_add_pd(vj.z, jump.z);
        }
        _mm512_store_pd(block.v_x, _mm512_sub_pd(vi.x, vj.x));
        _mm512_store_pd(block.v_y, _mm512_sub_pd(vi.y, vj.y));
        _mm512_store_pd(block.v_z, _mm512_sub_pd(vi.z, vj.z));
        const Lanes wi = gather([&](int l) { return load(omega[body_i[l]]); });
        store_lanes(wi, block.wi_x, block.wi_y, block.wi_z);
        const Lanes wj = gather([&](int l) { return load(omega[body_j[l]]); });
        store_lanes(wj, block.wj_x, block.wj_y, block.wj_z);
        const Lanes xi = gather([&](int l) { return load_or_zero(spring[cand[l]], keep[l]); });
        store_lanes(xi, block.s_x, block.s_y, block.s_z);
      }
#else
      for (int l = 0; l < lanes; ++l) {
        const std::int32_t c = touching[start + static_cast<std::size_t>(std::min(l, used - 1))];
        const std::int32_t p = list.pair_of[c];
        const BodyPair& bp = list.body_pairs[p];
        const SphereOffset& a = offset[list.sphere_a[c]];
        const SphereOffset& b = offset[list.sphere_b[c]];
        const Vec3& d = branch[p];
        block.branch_x[l] = d.x(), block.branch_y[l] = d.y(), block.branch_z[l] = d.z();
        if constexpr (!Centred) {
          block.a_x[l] = a.x, block.a_y[l] = a.y, block.a_z[l] = a.z;
          block.b_x[l] = b.x, block.b_y[l] = b.y, block.b_z[l] = b.z;
        }
        if constexpr (!Uniform) block.a_r[l] = a.radius, block.b_r[l] = b.radius;
        const Vec3 v = sheared ? Vec3(bodies.velocity[bp.i] - (bodies.velocity[bp.j] + image_velocity[p]))
                               : Vec3(bodies.velocity[bp.i] - bodies.velocity[bp.j]);
        block.v_x[l] = v.x(), block.v_y[l] = v.y(), block.v_z[l] = v.z();
        const Vec3& wi = frames.angular_velocity[bp.i];
        const Vec3& wj = frames.angular_velocity[bp.j];
        block.wi_x[l] = wi.x(), block.wi_y[l] = wi.y(), block.wi_z[l] = wi.z();
        block.wj_x[l] = wj.x(), block.wj_y[l] = wj.y(), block.wj_z[l] = wj.z();
        if constexpr (!Uniform) block.m_eff[l] = list.pair_m_eff[p];
        if (l < used) {  // (the copies padding a short last block leave the springs alone)
          if (list.last_touch[c] != evaluation - 1) list.spring[c].setZero();
          list.last_touch[c] = evaluation;
        }
        const Vec3& xi = list.spring[c];
        block.s_x[l] = xi.x(), block.s_y[l] = xi.y(), block.s_z[l] = xi.z();
      }
#endif
    };
    // Adds a block's forces and torques to the bodies' sums in list order, and stores its springs
    // (and, when asked, the totals and records).
    const auto sum = [&](LawBlock& block, std::size_t start, int used, const BlockIndex& ix) __attribute__((always_inline)) {
      (void)ix;
#ifdef SUPERDEM_LANE_ROWS
      const std::int32_t(&cand)[lanes] = ix.cand;
      const std::int32_t(&body_i)[lanes] = ix.body_i;
      const std::int32_t(&body_j)[lanes] = ix.body_j;
#endif
#ifdef SUPERDEM_LANE_ROWS
      if (sums_only) {  // (a step's pass: the sums and the springs only)
        using namespace lane_rows;
        // (Mirrored: t + ti where t - tj; the law of a step's pass then leaves tj out.)
        const bool mirrored = mirrored_levers(Uniform, contact_point);
        __m256d f[lanes], ti[lanes], tj[lanes], xi[lanes];
        to_rows(block.f_x, block.f_y, block.f_z, f);
        to_rows(block.ti_x, block.ti_y, block.ti_z, ti);
        if (!mirrored) to_rows(block.tj_x, block.tj_y, block.tj_z, tj);
        to_rows(block.s_x, block.s_y, block.s_z, xi);
        Vec3* const force = bodies.force.data();
        Vec3* const torque = bodies.torque.data();
        Vec3* const spring = list.spring.data();
        if (RowSums) {
          const auto row = [](double* rows, std::int32_t b) { return rows + 4 * static_cast<std::ptrdiff_t>(b); };
          // A lane's force subtracted from j's row, its torque on j added to j's, its spring stored.
          const auto sum_j_and_spring = [&](int l) __attribute__((always_inline)) {
            double* const fj = row(force_rows, body_j[l]);
            _mm256_store_pd(fj, _mm256_sub_pd(_mm256_load_pd(fj), f[l]));
            double* const tjr = row(torque_rows, body_j[l]);
            if (mirrored) {
              _mm256_store_pd(tjr, _mm256_add_pd(_mm256_load_pd(tjr), ti[l]));
            } else {
              _mm256_store_pd(tjr, _mm256_sub_pd(_mm256_load_pd(tjr), tj[l]));
            }
            store(spring[cand[l]], xi[l]);
          };
          if constexpr (!SkipCap) {
            // Where lanes often slide (the cap kept in every block: a flowing contact network),
            // each lane's sums are added into its rows, i's as j's. Holding i's sums in registers
            // while consecutive lanes share it (below) saves two loads and stores a lane but
            // branches where i changes, which build/kernel's steps found 7% slower on the
            // sheared spheres and 3% faster on the dense spheres at rest, and neither on the
            // clumps. The same additions in the same order: the same bits either way.
            for (int l = 0; l < used; ++l) {
              double* const fi = row(force_rows, body_i[l]);
              _mm256_store_pd(fi, _mm256_add_pd(_mm256_load_pd(fi), f[l]));
              double* const tir = row(torque_rows, body_i[l]);
              _mm256_store_pd(tir, _mm256_add_pd(_mm256_load_pd(tir), ti[l]));
              sum_j_and_spring(l);
            }
            return;
          }
          __m256d force_i = _mm256_load_pd(row(force_rows, body_i[0])), torque_i = _mm256_load_pd(row(torque_rows, body_i[0]));
          for (int l = 0; l < used; ++l) {
            if (l > 0 && body_i[l] != body_i[l - 1]) {
              _mm256_store_pd(row(force_rows, body_i[l - 1]), force_i);
              _mm256_store_pd(row(torque_rows, body_i[l - 1]), torque_i);
              force_i = _mm256_load_pd(row(force_rows, body_i[l])), torque_i = _mm256_load_pd(row(torque_rows, body_i[l]));
            }
            force_i = _mm256_add_pd(force_i, f[l]), torque_i = _mm256_add_pd(torque_i, ti[l]);
            sum_j_and_spring(l);
          }
          _mm256_store_pd(row(force_rows, body_i[used - 1]), force_i);
          _mm256_store_pd(row(torque_rows, body_i[used - 1]), torque_i);
          return;
        }
        // Body i's sums stay in registers while consecutive lanes share it (the list is in key
        // order, so they often do): a masked store is not forwarded to the next load of the
        // same place, and would stall it. Its lanes are the only ones that touch body i, so
        // the sums are the same operations in the same order.
        __m256d force_i = load(force[body_i[0]]), torque_i = load(torque[body_i[0]]);
        for (int l = 0; l < used; ++l) {
          if (l > 0 && body_i[l] != body_i[l - 1]) {
            store(force[body_i[l - 1]], force_i), store(torque[body_i[l - 1]], torque_i);
            force_i = load(force[body_i[l]]), torque_i = load(torque[body_i[l]]);
          }
          force_i = _mm256_add_pd(force_i, f[l]);
          subtract(force[body_j[l]], f[l]);
          torque_i = _mm256_add_pd(torque_i, ti[l]);
          if (mirrored) {
            add(torque[body_j[l]], ti[l]);
          } else {
            subtract(torque[body_j[l]], tj[l]);
          }
          store(spring[cand[l]], xi[l]);
        }
        store(force[body_i[used - 1]], force_i), store(torque[body_i[used - 1]], torque_i);
        return;
      }
#endif
      for (int l = 0; l < used; ++l) {
        const std::size_t k = start + static_cast<std::size_t>(l);
        const std::int32_t c = touching[k];
        const std::int32_t p = list.pair_of[c];
        const BodyPair& bp = list.body_pairs[p];
        const Vec3 d = Compacted ? Vec3(touch_x[k], touch_y[k], touch_z[k]) : branch[p];
        const Vec3 f(block.f_x[l], block.f_y[l], block.f_z[l]);
        bodies.force[bp.i] += f;
        bodies.force[bp.j] -= f;
        bodies.torque[bp.i] += Vec3(block.ti_x[l], block.ti_y[l], block.ti_z[l]);
        bodies.torque[bp.j] -= Vec3(block.tj_x[l], block.tj_y[l], block.tj_z[l]);
        Vec3& spring = list.spring[c];
        spring = Vec3(block.s_x[l], block.s_y[l], block.s_z[l]);
        const bool counted = !owned || (*owned)[bp.i];
        if (observe && counted) {
          ++totals.sphere_contacts;
          if (p != last_pair) ++totals.body_contacts;
          totals.elastic_energy +=
              0.5 * params.kn * block.overlap[l] * block.overlap[l] + 0.5 * params.kt * spring.squaredNorm();
          totals.virial += d * f.transpose();
        }
        if (options.records && counted)
          options.records->push_back({bp.i, bp.j, frames.sphere_in_shape[list.sphere_a[c]],
                                      frames.sphere_in_shape[list.sphere_b[c]],
                                      Vec3(block.n_x[l], block.n_y[l], block.n_z[l]), block.overlap[l],
                                      block.normal_force[l], f, d,
                                      Vec3(block.li_x[l], block.li_y[l], block.li_z[l])});
        last_pair = p;
      }
    };
    // Whole groups, also at the end of the list: a block past it repeats the last pair and is
    // dropped, so that every contact goes through the one instantiation (with the fused
    // operations written out its rounding would be the same in another, but there is less code).
    // Such a block counts in the cap's choice (at most three a pass, against the pass's blocks).
    for (std::size_t start = 0; start < n_hit; start += law_group * lanes) {
      BlockIndex ix[law_group];
      int used[law_group];
      for (int k = 0; k < law_group; ++k) {
        const std::size_t first = start + static_cast<std::size_t>(k * lanes);
        used[k] = first < n_hit ? static_cast<int>(std::min<std::size_t>(lanes, n_hit - first)) : 0;
        if (used[k] > 0) {
          fill(*group[k], first, used[k], ix[k]);
        } else {
          fill(*group[k], n_hit - 1, 1, ix[k]);
        }
      }
      sliding_blocks += law.template operator()<SkipCap>();
      for (int k = 0; k < law_group; ++k) {
        if (used[k] > 0) sum(*group[k], start + static_cast<std::size_t>(k * lanes), used[k], ix[k]);
      }
    }
#ifdef SUPERDEM_LANE_ROWS
    if (RowSums) {
      // (The sums start at +0 and are never -0: the same bits as added to zeroed bodies.)
      lane_rows::rows_to_vec3<true>(force_rows, bodies.force.data()->data(), n_bodies);
      lane_rows::rows_to_vec3<true>(torque_rows, bodies.torque.data()->data(), n_bodies);
    }
#endif
    if (SkipCap || scratch.blocks == 0 || ++scratch.passes_since_try >= 256) {
      scratch.blocks = (n_hit + lanes - 1) / lanes, scratch.sliding_blocks = SkipCap ? sliding_blocks : 0;
      scratch.passes_since_try = 0;
    }
  };
  const auto with_sums = [&]<bool Centred, bool Uniform, bool Compacted>() {
    if (row_sums) {
      skip_cap ? passes.template operator()<Centred, Uniform, true, Compacted, true>()
               : passes.template operator()<Centred, Uniform, false, Compacted, true>();
    } else {
      skip_cap ? passes.template operator()<Centred, Uniform, true, Compacted>()
               : passes.template operator()<Centred, Uniform, false, Compacted>();
    }
  };
  if (uniform && scratch.compacted) {
    with_sums.template operator()<true, true, true>();
  } else if (uniform) {
    with_sums.template operator()<true, true, false>();
  } else if (frames.all_centred) {
    with_sums.template operator()<true, false, false>();
  } else {
    with_sums.template operator()<false, false, false>();
  }
  const std::size_t n_touching = n_hit;
  std::vector<std::int32_t> wall_bodies;  // (bodies with a wall contact, for `forced`)

  // Walls: every contact sphere of a body whose bounding sphere reaches the plane.
  for (std::size_t w = 0; w < state.walls.size(); ++w) {
    const Wall& wall = state.walls[w];
    for (std::size_t body = 0; body < bodies.size(); ++body) {
      if (owned && !(*owned)[body]) continue;
      const Shape& shape = state.shapes[bodies.shape[body]];
      const double height = (bodies.position[body] - wall.point).dot(wall.normal);
      if (height > shape.bounding_radius) continue;
      for (int k = frames.first[body]; k < frames.first[body + 1]; ++k) {
        const SphereOffset& s = offset[k];
        const Vec3 os(s.x, s.y, s.z);
        const double h = height + os.dot(wall.normal);
        const double overlap = s.radius - h;
        if (overlap <= 0.0) continue;
        PairGeometry g;
        g.normal = wall.normal;
        g.overlap = overlap;
        g.lever_i = contact_point ? os - (h + 0.5 * overlap) * wall.normal : os - s.radius * wall.normal;
        g.lever_j = Vec3::Zero();
        auto& entry = wall_contacts.entries[{bodies.id[body], frames.sphere_in_shape[k], static_cast<std::int32_t>(w)}];
        if (entry.last_touch != evaluation - 1) entry.spring.setZero();
        entry.last_touch = evaluation;
        double normal_force;
        const Vec3 f = contact_force(params, g, bodies.velocity[body], frames.angular_velocity[body],
                                     wall.velocity, Vec3::Zero(), Vec3::Zero(), shape.mass(), entry.spring, dt,
                                     update, normal_force);
        bodies.force[body] += f;
        bodies.torque[body] += g.lever_i.cross(f);
        if (forced) wall_bodies.push_back(static_cast<std::int32_t>(body));
        totals.wall_force[w] -= f;
        if (options.records)
          options.records->push_back({static_cast<int>(body), -1 - static_cast<int>(w), frames.sphere_in_shape[k], -1,
                                      g.normal, overlap, normal_force, f, Vec3::Zero(), g.lever_i});
        if (observe) {
          ++totals.wall_contacts;
          totals.elastic_energy += 0.5 * params.kn * overlap * overlap + 0.5 * params.kt * entry.spring.squaredNorm();
        }
      }
    }
  }
  // Forget wall springs that did not touch now (they would restart from zero anyway).
  if (!state.walls.empty()) {
    std::erase_if(wall_contacts.entries, [&](const auto& e) { return e.second.last_touch != evaluation; });
  }
  // The bodies forced now, listed when they must be few (at most two per contact).
  if (forced) {
    const std::size_t n = bodies.size();
    forced->all = 8 * (2 * n_touching + wall_bodies.size()) >= n;
    forced->slots.clear();
    if (!forced->all) {
      std::vector<unsigned char>& mark = forced->mark;
      if (mark.size() != n) mark.assign(n, 0);
      const auto put = [&](std::int32_t b) {
        if (!mark[b]) mark[b] = 1, forced->slots.push_back(b);
      };
      for (std::size_t k = 0; k < n_touching; ++k) {
        const BodyPair& bp = list.body_pairs[list.pair_of[touching[k]]];
        put(bp.i), put(bp.j);
      }
      for (const std::int32_t b : wall_bodies) put(b);
      for (const std::int32_t b : forced->slots) mark[b] = 0;
    }
  }
  return totals;
}

}  // namespace superdem
