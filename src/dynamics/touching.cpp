// Pass 1 of the force pass (compute_forces, force_pass.cpp): the list's candidates that touch
// now, with their branch vectors (find_touching).
#include "boundary/periodic.hpp"
#include "dynamics/force_pass.hpp"
#include "dynamics/force_pass_parts.hpp"

namespace superdem {

using namespace force_pass_parts;

namespace {

/// The candidates that touch, for spheres anywhere in their bodies or all at their centres
/// (Centred: the offsets are zeros and only the radii are read; Uniform: one radius).
/// (Branch-free: every candidate is written, and the count advances on a touch; whether a
/// candidate touches is unpredictable in a sheared or dilute scene.)
template <bool Centred, bool Uniform>
std::size_t touching_candidates(const ContactList& list, const SphereFrames& frames, const Vec3* branch,
                                const SameSpheres& same, std::int32_t* hit) {
  const SphereOffset* offset = frames.offset.data();
  std::size_t n_hit = 0;
  for (std::size_t c = 0; c < list.sphere_a.size(); ++c) {
    const SphereOffset& a = offset[list.sphere_a[c]];
    const SphereOffset& b = offset[list.sphere_b[c]];
    const Vec3& d = branch[list.pair_of[c]];
    const double ax = Centred ? 0.0 : a.x, ay = Centred ? 0.0 : a.y, az = Centred ? 0.0 : a.z;
    const double bx = Centred ? 0.0 : b.x, by = Centred ? 0.0 : b.y, bz = Centred ? 0.0 : b.z;
    const double dx = d.x() + ax - bx, dy = d.y() + ay - by, dz = d.z() + az - bz;
    const double reach = Uniform ? same.radius + same.radius : a.radius + b.radius;
    hit[n_hit] = static_cast<std::int32_t>(c);
    n_hit += dx * dx + dy * dy + dz * dz < reach * reach;
  }
  return n_hit;
}

#ifdef SUPERDEM_LANE_ROWS
/// The branch vectors and the touch test in one loop, `lanes` pairs at a time as rows, for a
/// list of one candidate per body pair (pair_of[c] == c: centred spheres of one shape). The
/// arithmetic is that of the two loops it replaces, lane by lane: the minimum image (and a
/// sheared box's image velocity), then touching_candidates<true, true>'s test. What the force
/// pass needs of a touching pair (branch, image velocity, body slots) is compressed into the
/// scratch's touch_* arrays in touching order, so that the pass reads them as whole vectors
/// instead of gathering them (ForceScratch::compacted).
std::size_t touching_spheres(const SystemState& state, ContactList& list, const PeriodicImages& images, bool sheared,
                             const SameSpheres& same, std::int64_t evaluation, ForceScratch& scratch) {
  using namespace lane_rows;
  const Vec3* const position = state.bodies.position.data();
  const BodyPair* const pairs = list.body_pairs.data();
  const std::size_t n = list.body_pairs.size();
  for (auto* v : {&scratch.touch_x, &scratch.touch_y, &scratch.touch_z, &scratch.touch_jump}) {
    if (v->size() < n + lanes) v->resize(n + lanes);
  }
  for (auto* v : {&scratch.touch_i, &scratch.touch_j, &scratch.touch_keep}) {
    if (v->size() < n + lanes) v->resize(n + lanes);
  }
  double* const out_x = scratch.touch_x.data();
  double* const out_y = scratch.touch_y.data();
  double* const out_z = scratch.touch_z.data();
  double* const out_jump = scratch.touch_jump.data();
  std::int32_t* const out_i = scratch.touch_i.data();
  std::int32_t* const out_j = scratch.touch_j.data();
  std::int32_t* const out_keep = scratch.touch_keep.data();
  std::int32_t* const hit = scratch.touching.data();
  // The springs' restarts (ForceScratch::touch_keep): a touching pair's spring carries on only
  // if it also touched at the previous evaluation, and the pair is marked as touching now.
  std::int64_t* const last_touch = list.last_touch.data();
  const __m512i previous = _mm512_set1_epi64(evaluation - 1), now = _mm512_set1_epi64(evaluation);
  const double reach = same.radius + same.radius;
  const __m512d reach_squared = _mm512_set1_pd(reach * reach);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const bool periodic = images.all_periodic() && !sheared;
  std::size_t n_hit = 0, c = 0;
  for (; c + lanes <= n; c += lanes) {
    __m256d row_i[lanes], row_j[lanes];
    alignas(32) std::int32_t slot_i[lanes], slot_j[lanes];
    for (int l = 0; l < lanes; ++l) {
      slot_i[l] = pairs[c + l].i, slot_j[l] = pairs[c + l].j;
      row_i[l] = load(position[slot_i[l]]), row_j[l] = load(position[slot_j[l]]);
    }
    const Lanes xi = to_lanes(row_i), xj = to_lanes(row_j);
    alignas(64) double dx[lanes], dy[lanes], dz[lanes], jump[lanes];
    _mm512_store_pd(dx, _mm512_sub_pd(xi.x, xj.x));
    _mm512_store_pd(dy, _mm512_sub_pd(xi.y, xj.y));
    _mm512_store_pd(dz, _mm512_sub_pd(xi.z, xj.z));
    if (sheared) images.image_velocity_jump(dy, jump);  // (from the raw differences)
    if (periodic) {
      images.minimum_image_periodic(dx, dy, dz);
    } else {
      images.minimum_image(dx, dy, dz);
    }
    alignas(64) double d2[lanes];
#pragma GCC ivdep
    for (int l = 0; l < lanes; ++l) {
      const double x = dx[l] + 0.0 - 0.0, y = dy[l] + 0.0 - 0.0, z = dz[l] + 0.0 - 0.0;  // (as the test's)
      d2[l] = x * x + y * y + z * z;
    }
    const __mmask8 touch = _mm512_cmp_pd_mask(_mm512_load_pd(d2), reach_squared, _CMP_LT_OQ);
    const auto put = [&](double* out, const double* in) {
      _mm512_storeu_pd(out + n_hit, _mm512_maskz_compress_pd(touch, _mm512_load_pd(in)));
    };
    const auto put_slot = [&](std::int32_t* out, __m256i in) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + n_hit), _mm256_maskz_compress_epi32(touch, in));
    };
    put(out_x, dx), put(out_y, dy), put(out_z, dz);
    if (sheared) put(out_jump, jump);
    put_slot(out_i, _mm256_load_si256(reinterpret_cast<const __m256i*>(slot_i)));
    put_slot(out_j, _mm256_load_si256(reinterpret_cast<const __m256i*>(slot_j)));
    put_slot(hit, _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(c)), lane));
    const __mmask8 kept = _mm512_mask_cmpeq_epi64_mask(touch, _mm512_loadu_si512(last_touch + c), previous);
    _mm512_mask_storeu_epi64(last_touch + c, touch, now);
    put_slot(out_keep, _mm256_maskz_mov_epi32(kept, _mm256_set1_epi32(1)));
    n_hit += static_cast<std::size_t>(__builtin_popcount(touch));
  }
  for (; c < n; ++c) {
    const Vec3 raw = position[pairs[c].i] - position[pairs[c].j];
    const Vec3 d = periodic ? images.minimum_image_periodic(raw) : images.minimum_image(raw);
    if (sheared) out_jump[n_hit] = images.image_velocity_jump(raw);
    out_x[n_hit] = d.x(), out_y[n_hit] = d.y(), out_z[n_hit] = d.z();
    out_i[n_hit] = pairs[c].i, out_j[n_hit] = pairs[c].j;
    const double dx = d.x() + 0.0 - 0.0, dy = d.y() + 0.0 - 0.0, dz = d.z() + 0.0 - 0.0;
    hit[n_hit] = static_cast<std::int32_t>(c);
    out_keep[n_hit] = last_touch[c] == evaluation - 1;
    const bool touch = dx * dx + dy * dy + dz * dz < reach * reach;
    if (touch) last_touch[c] = evaluation;
    n_hit += touch;
  }
  // The padding: copies of the last touching entry (a short last block repeats it).
  for (std::size_t k = n_hit; n_hit > 0 && k < n_hit + lanes; ++k) {
    out_x[k] = out_x[n_hit - 1], out_y[k] = out_y[n_hit - 1], out_z[k] = out_z[n_hit - 1];
    out_jump[k] = out_jump[n_hit - 1], out_i[k] = out_i[n_hit - 1], out_j[k] = out_j[n_hit - 1];
    out_keep[k] = out_keep[n_hit - 1], hit[k] = hit[n_hit - 1];
  }
  return n_hit;
}
#endif

}  // namespace

std::size_t find_touching(const SystemState& state, const SphereFrames& frames, ContactList& list,
                          [[maybe_unused]] std::int64_t evaluation, ForceScratch& scratch) {
  const Bodies& bodies = state.bodies;
  const Box& box = state.box;
  // Per body pair: the minimum-image branch vector and the image's velocity jump (shear).
  const std::size_t n_pairs = list.body_pairs.size();
  std::vector<Vec3>& branch = scratch.branch;
  // (The image velocity is a whole vector read from memory: a scalar put into a vector here
  // costs a failed store-to-load forward per contact, about a tenth of the kernel.)
  std::vector<Vec3>& image_velocity = scratch.image_velocity;
  const PeriodicImages images(box);
  // The touching candidates' indices: a prefix of a buffer that only grows, so no step
  // zero-fills it (room for one more vector of lanes, which the row scan stores whole).
  const std::size_t n_candidates = list.sphere_a.size();
  std::vector<std::int32_t>& touching = scratch.touching;
  if (touching.size() < n_candidates + lanes) touching.resize(n_candidates + lanes);
  std::int32_t* hit = touching.data();
  const bool uniform = uniform_spheres(state, frames);
  const SameSpheres same = uniform ? same_spheres(state) : SameSpheres{};
  // Only a sheared box moves an image relative to its body; elsewhere the jump is zero and is
  // neither computed nor read.
  const bool sheared = box.tilt_xy_rate != 0.0;
  scratch.compacted = false;
#ifdef SUPERDEM_LANE_ROWS
  // One sphere per body and one candidate per pair: then candidate c is pair c.
  if (uniform && frames.offset.size() == bodies.size() && n_candidates == n_pairs) {
    scratch.compacted = true;
    return touching_spheres(state, list, images, sheared, same, evaluation, scratch);
  }
#endif
  // (Per pair, written only here: the row scan above compacts the touching pairs' instead.)
  branch.resize(n_pairs);
  image_velocity.resize(n_pairs);
  if (images.all_periodic() && !sheared) {  // (the usual box: a loop without branches)
    for (std::size_t p = 0; p < n_pairs; ++p) {
      const BodyPair& bp = list.body_pairs[p];
      branch[p] = images.minimum_image_periodic(bodies.position[bp.i] - bodies.position[bp.j]);
    }
  } else {
    for (std::size_t p = 0; p < n_pairs; ++p) {
      const BodyPair& bp = list.body_pairs[p];
      const Vec3 raw = bodies.position[bp.i] - bodies.position[bp.j];
      branch[p] = images.minimum_image(raw);
      if (sheared) image_velocity[p] = Vec3(images.image_velocity_jump(raw), 0.0, 0.0);
    }
  }
  if (uniform) return touching_candidates<true, true>(list, frames, branch.data(), same, hit);
  if (frames.all_centred) return touching_candidates<true, false>(list, frames, branch.data(), same, hit);
  return touching_candidates<false, false>(list, frames, branch.data(), same, hit);
}

}  // namespace superdem
