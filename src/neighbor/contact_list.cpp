#include "neighbor/contact_list.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <tuple>
#include <utility>

#include "boundary/periodic.hpp"
#include "contact/contact_law.hpp"
#include "io/error.hpp"
#include "math/quaternion.hpp"

namespace superdem {

double ContactList::required_reach(const SystemState& state) const {
  double largest = 0.0;
  for (int s : state.bodies.shape) largest = std::max(largest, state.shapes[s].bounding_radius);
  return 2.0 * largest + skin_;
}

/// The body pairs of the cell path. Centres are first reduced into the box (periodic axes),
/// so that a centre's cell and its coordinates agree (the reduction changes a centre by a
/// lattice vector, which no distance modulo the lattice sees), and binned in cells of at least
/// the reach, with a layer of cells around the box that holds the images of the centres in the
/// box's outer cells: each image at its own coordinates (with the tilt across y, then brought
/// within x's layer), so that every image within reach of a centre in the box lies in one of
/// the 3 x 3 x 3 cells around it. The cells are numbered x fastest and binned by a counting
/// sort, so that the three cells of a row of that block are one run of entries: a body is
/// tested against its nine runs, without branches (a cell holds one or two bodies: nested loops
/// over cell pairs were mostly mispredicted loop exits). A pair is kept by the body of the
/// smaller id, at the one image within reach (the box is more than twice the reach across,
/// check_box_reach), so it is met exactly once. The bodies are visited in slot order and each
/// one's partners put in id order: in the serial engine (slots in id order) the pairs come out
/// in key order (returns whether they do), and need no sort_body_pairs.
bool ContactList::bin_pairs(const SystemState& state, const Eigen::Vector3i& cells,
                            const std::vector<char>* owned) {
  const Bodies& bodies = state.bodies;
  const Box& box = state.box;
  const int n = static_cast<int>(bodies.size());
  const Vec3 inverse(1.0 / box.length.x(), 1.0 / box.length.y(), 1.0 / box.length.z());
  const double tilt = tilt_within_half_box(box);  // (the same images)
  const int wide_x = cells.x() + 2, wide_y = cells.y() + 2, wide_count = wide_x * wide_y * (cells.z() + 2);
  // Cells -1 to cells(a) along each axis: the box's, and the layer around it.
  auto index = [&](int x, int y, int z) { return ((z + 1) * wide_y + (y + 1)) * wide_x + (x + 1); };
  auto cell_of = [&](double x, int a) {
    return static_cast<int>(std::floor((x - box.lo(a)) * inverse(a) * cells(a)));
  };
  const Vec3 x_image(box.length.x(), 0.0, 0.0), y_image(tilt, box.length.y(), 0.0),
      z_image(0.0, 0.0, box.length.z());
  bin_entries_.clear();
  bin_cell_.resize(n);
  for (int b = 0; b < n; ++b) {
    Vec3 x = bodies.position[b];
    if (box.periodic[1]) {
      const double wraps = std::floor((x.y() - box.lo.y()) * inverse.y());
      x.y() -= wraps * box.length.y();
      x.x() -= wraps * tilt;
    }
    for (int a : {0, 2})
      if (box.periodic[a]) x(a) -= std::floor((x(a) - box.lo(a)) * inverse(a)) * box.length(a);
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) c(a) = std::clamp(cell_of(x(a), a), 0, cells(a) - 1);
    bin_cell_[b] = index(c.x(), c.y(), c.z());
    bin_entries_.push_back({x, bin_cell_[b], b, true});
    // The images in the layer: across an axis from its outer cells; across y, where the tilt
    // puts them along x (one or two of the three x images of the shifted centre).
    auto step = [&](int a) { return !box.periodic[a] ? 0 : c(a) == 0 ? 1 : c(a) == cells(a) - 1 ? -1 : 0; };
    const int step_x = step(0), step_y = step(1), step_z = step(2);
    for (const int wz : {0, 1}) {
      if (wz == 1 && step_z == 0) break;
      for (const int wy : {0, 1}) {
        if (wy == 1 && step_y == 0) break;
        const int sz = wz * step_z, sy = wy * step_y;
        const Vec3 across = x + static_cast<double>(sy) * y_image + static_cast<double>(sz) * z_image;
        const int cy = c.y() + sy * cells.y(), cz = c.z() + sz * cells.z();
        if (sy == 0) {
          if (sz != 0) bin_entries_.push_back({across, index(c.x(), cy, cz), b, false});
          if (step_x != 0)
            bin_entries_.push_back({across + static_cast<double>(step_x) * x_image,
                                    index(c.x() + step_x * cells.x(), cy, cz), b, false});
          continue;
        }
        for (const int wx : {-1, 0, 1}) {
          if (wx != 0 && !box.periodic[0]) continue;
          const Vec3 image = across + static_cast<double>(wx) * x_image;
          const int cx = cell_of(image.x(), 0);
          if (cx >= -1 && cx <= cells.x()) bin_entries_.push_back({image, index(cx, cy, cz), b, false});
        }
      }
    }
  }
  // The entries in cell order (a counting sort), as columns.
  const std::size_t m = bin_entries_.size();
  bin_start_.assign(wide_count + 1, 0);
  for (const BinEntry& e : bin_entries_) ++bin_start_[e.cell + 1];
  for (int c = 0; c < wide_count; ++c) bin_start_[c + 1] += bin_start_[c];
  for (auto* v : {&bin_x_, &bin_y_, &bin_z_, &bin_radius_}) v->resize(m + 8);
  bin_id_.resize(m + 8), bin_owned_.resize(m + 8), bin_slot_.resize(m + 8), bin_home_.resize(n);
  bin_hits_.resize(m + 72);  // (a body's hits, and a word of eight per row written whole)
  {
    std::vector<int> cursor(bin_start_.begin(), bin_start_.end() - 1);
    for (const BinEntry& e : bin_entries_) {
      const int k = cursor[e.cell]++;
      bin_x_[k] = e.centre.x(), bin_y_[k] = e.centre.y(), bin_z_[k] = e.centre.z();
      bin_radius_[k] = state.shapes[bodies.shape[e.slot]].bounding_radius;
      bin_id_[k] = bodies.id[e.slot];
      bin_owned_[k] = owned ? (*owned)[e.slot] : 1;
      bin_slot_[k] = e.slot;
      if (e.home) bin_home_[e.slot] = k;
    }
  }
  // Eight entries past the last, too far to pass: a row is read in whole words of eight.
  for (std::size_t k = m; k < m + 8; ++k) {
    bin_x_[k] = bin_y_[k] = bin_z_[k] = sphere_group_far, bin_radius_[k] = 0.0;
    bin_id_[k] = std::numeric_limits<std::int64_t>::min(), bin_owned_[k] = 0, bin_slot_[k] = 0;
  }
  const double *__restrict ex = bin_x_.data(), *__restrict ey = bin_y_.data(), *__restrict ez = bin_z_.data(),
               *__restrict er = bin_radius_.data();
  const std::int64_t *__restrict eid = bin_id_.data(), *__restrict eowned = bin_owned_.data();
  int* __restrict hits = bin_hits_.data();
  for (int b = 0; b < n; ++b) {
    const int c = bin_cell_[b], k = bin_home_[b];  // the body's entry: its reduced centre
    const double xi = ex[k], yi = ey[k], zi = ez[k], ri = er[k];
    const std::int64_t id = eid[k], mine = eowned[k];
    int found = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy) {
        // The row's three cells, row - 1 to row + 1, by words of eight entries (a row holds a
        // few: mostly one word, so that the loop's exit is predicted), the lanes past its end
        // masked.
        const int row = c + (dz * wide_y + dy) * wide_x, end = bin_start_[row + 2];
        for (int e0 = bin_start_[row - 1]; e0 < end; e0 += 8) {
#ifdef __AVX512F__
          // (The compiler made the lanes' loop eight scalar ones.)
          const int left = end - e0;
          const __mmask8 valid = left >= 8 ? 0xff : static_cast<__mmask8>((1u << left) - 1u);
          const __m512d dx = _mm512_sub_pd(_mm512_set1_pd(xi), _mm512_loadu_pd(ex + e0));
          const __m512d dy = _mm512_sub_pd(_mm512_set1_pd(yi), _mm512_loadu_pd(ey + e0));
          const __m512d dz = _mm512_sub_pd(_mm512_set1_pd(zi), _mm512_loadu_pd(ez + e0));
          const __m512d d2 =
              _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
          const __m512d cut =
              _mm512_add_pd(_mm512_add_pd(_mm512_set1_pd(ri), _mm512_loadu_pd(er + e0)), _mm512_set1_pd(skin_));
          const __m512i partner = _mm512_loadu_si512(eid + e0);
          __mmask8 pass = _mm512_mask_cmp_pd_mask(valid, d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ);
          pass = _mm512_mask_cmpgt_epi64_mask(pass, partner, _mm512_set1_epi64(id));
          if (!mine) {
            const __m512i theirs = _mm512_loadu_si512(eowned + e0);
            pass = _mm512_mask_test_epi64_mask(pass, theirs, theirs);
          }
          const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(e0), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
          _mm256_storeu_si256(reinterpret_cast<__m256i*>(hits + found), _mm256_maskz_compress_epi32(pass, index));
          found += __builtin_popcount(pass);
#else
          std::int64_t pass[8];
          for (int l = 0; l < 8; ++l) {
            const int e = e0 + l;
            const double dx = xi - ex[e], dy = yi - ey[e], dz = zi - ez[e];
            const double d2 = (dx * dx + dy * dy) + dz * dz, cut = ri + er[e] + skin_;
            pass[l] = (d2 < cut * cut) & (eid[e] > id) & ((mine | eowned[e]) != 0) & (e < end);
          }
          for (int l = 0; l < 8; ++l) {  // branch-free compaction
            hits[found] = e0 + l;
            found += static_cast<int>(pass[l]);
          }
#endif
        }
      }
    for (int h = 1; h < found; ++h) {  // the partners by id (a few: insertion)
      const int e = hits[h];
      int g = h;
      for (; g > 0 && eid[hits[g - 1]] > eid[e]; --g) hits[g] = hits[g - 1];
      hits[g] = e;
    }
    for (int h = 0; h < found; ++h) {
      body_pairs.push_back({b, bin_slot_[hits[h]]});
    }
  }
  return std::is_sorted(bodies.id.begin(), bodies.id.end());
}

void ContactList::build_body_pairs(const SystemState& state, const std::vector<char>* owned) {
  const Bodies& bodies = state.bodies;
  const Box& box = state.box;
  const std::size_t n = bodies.size();
  double largest = 0.0;
  for (int s : bodies.shape) largest = std::max(largest, state.shapes[s].bounding_radius);
  const double reach = 2.0 * largest + skin_;
  body_pairs.clear();
  const PeriodicImages images(box);
  auto consider = [&](int i, int j) {
    if (owned && !(*owned)[i] && !(*owned)[j]) return;  // a ghost pair: no owned body needs it
    if (bodies.id[i] > bodies.id[j]) std::swap(i, j);    // i: the smaller id (see the header)
    const Shape& si = state.shapes[bodies.shape[i]];
    const Shape& sj = state.shapes[bodies.shape[j]];
    const double cut = si.bounding_radius + sj.bounding_radius + skin_;
    const Vec3 d = images.minimum_image(bodies.position[i] - bodies.position[j]);
    if (d.squaredNorm() < cut * cut) body_pairs.push_back({i, j});
  };
  // Cells of at least `reach` per side along each axis. Across y the tilt shifts the x search
  // (bin_pairs): with the tilt within half the box, a row's x offsets floor(t) - 1 to
  // ceil(t) + 1, |t| <= cells.x() / 2, are at most 4 distinct cells within one wrap of the box
  // when there are at least 4 along x.
  Eigen::Vector3i cells;
  for (int a = 0; a < 3; ++a) cells(a) = std::max(1, static_cast<int>(std::floor(box.length(a) / reach)));
  const bool tilted = tilt_within_half_box(box) != 0.0;
  const bool brute_force = n < 64 || cells.minCoeff() < 3 || (tilted && cells.x() < 4);
  binned_ = !brute_force;
  if (brute_force) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) consider(static_cast<int>(i), static_cast<int>(j));
  }
  if (brute_force || !bin_pairs(state, cells, owned)) sort_body_pairs(bodies);  // (else in key order already)
  pair_m_eff.resize(body_pairs.size());
  for (std::size_t p = 0; p < body_pairs.size(); ++p)
    pair_m_eff[p] = effective_mass(state.shapes[bodies.shape[body_pairs[p].i]].mass(),
                                   state.shapes[bodies.shape[body_pairs[p].j]].mass());
}

void ContactList::sort_body_pairs(const Bodies& bodies) {
  // By (id_i, id_j): a counting sort on the rank of id_i (slots are in id order in the serial
  // engine; on a rank of the parallel engine ghosts follow the owned bodies), then each body's
  // few partners by id_j: linear in the pairs.
  const std::vector<std::int64_t>& id = bodies.id;
  const std::size_t n = bodies.size();
  sort_rank_.resize(n);
  if (std::is_sorted(id.begin(), id.end())) {
    for (std::size_t b = 0; b < n; ++b) sort_rank_[b] = static_cast<int>(b);
  } else {
    sort_slots_.resize(n);
    for (std::size_t b = 0; b < n; ++b) sort_slots_[b] = static_cast<int>(b);
    std::sort(sort_slots_.begin(), sort_slots_.end(), [&](int a, int b) { return id[a] < id[b]; });
    for (std::size_t r = 0; r < n; ++r) sort_rank_[sort_slots_[r]] = static_cast<int>(r);
  }
  sort_start_.assign(n + 1, 0);
  for (const BodyPair& p : body_pairs) ++sort_start_[sort_rank_[p.i] + 1];
  for (std::size_t r = 0; r < n; ++r) sort_start_[r + 1] += sort_start_[r];
  sort_pairs_.resize(body_pairs.size());
  {
    std::vector<int> cursor(sort_start_.begin(), sort_start_.end() - 1);
    for (const BodyPair& p : body_pairs) sort_pairs_[cursor[sort_rank_[p.i]]++] = p;
  }
  for (std::size_t r = 0; r < n; ++r) {  // insertion sort: a body has a few partners
    for (int k = sort_start_[r] + 1; k < sort_start_[r + 1]; ++k) {
      const BodyPair p = sort_pairs_[k];
      int m = k;
      for (; m > sort_start_[r] && id[sort_pairs_[m - 1].j] > id[p.j]; --m) sort_pairs_[m] = sort_pairs_[m - 1];
      sort_pairs_[m] = p;
    }
  }
  body_pairs.swap(sort_pairs_);
}

void ContactList::build(const SystemState& state, const SphereFrames& frames, std::int64_t previous_evaluation) {
  // The springs of the pairs touching now, by identity, to carry over: taken from this list
  // (touching_springs' entries, without a branch per candidate), into a buffer kept between
  // builds, as every buffer of a build is (fresh memory is a page fault per page, which cost a
  // sheared sphere flow's builds more than their work).
  carried_.resize(sphere_a.size());
  std::size_t kept = 0;
  for (std::size_t c = 0; c < sphere_a.size(); ++c) {
    carried_[kept] = {key_of(state, frames, c), spring[c]};
    kept += last_touch[c] == previous_evaluation;
  }
  carried_.resize(kept);
  build_carrying(state, frames, previous_evaluation, nullptr);
}

void ContactList::build(const SystemState& state, const SphereFrames& frames, const std::vector<ContactSpring>& springs,
                        std::int64_t carried_touch, const std::vector<char>* owned) {
  carried_.clear();
  for (const ContactSpring& c : springs) carried_.push_back({{c.body_i, c.body_j, c.sphere_i, c.sphere_j}, c.spring});
  build_carrying(state, frames, carried_touch, owned);
}

void ContactList::build_carrying(const SystemState& state, const SphereFrames& frames, std::int64_t carried_touch,
                                 const std::vector<char>* owned) {
  const Bodies& bodies = state.bodies;
  std::vector<std::pair<SpringKey, Vec3>>& carried = carried_;
  const auto key_before = [](const auto& a, const auto& b) { return a.first < b.first; };
  if (!std::is_sorted(carried.begin(), carried.end(), key_before)) std::sort(carried.begin(), carried.end(), key_before);
  carried.erase(std::unique(carried.begin(), carried.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                carried.end());
  // The carried springs this list must take: those of pairs with a body in scope.
  std::size_t wanted = carried.size();
  if (owned) {
    std::vector<std::int64_t> owned_ids;
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if ((*owned)[b]) owned_ids.push_back(bodies.id[b]);
    std::sort(owned_ids.begin(), owned_ids.end());
    auto is_owned = [&](std::int64_t id) { return std::binary_search(owned_ids.begin(), owned_ids.end(), id); };
    wanted = static_cast<std::size_t>(std::count_if(carried.begin(), carried.end(), [&](const auto& e) {
      return is_owned(e.first.body_i) || is_owned(e.first.body_j);
    }));
  }

  build_body_pairs(state, owned);
  sphere_a.clear();
  sphere_b.clear();
  pair_of.clear();
  const PeriodicImages images(state.box);
  // Cull: the spheres of `body` that come within the skin of the other body's body-frame box.
  // Two necessary conditions for a sphere to have a candidate among the other's: within the
  // skin of the other's bounding sphere, and of its body-frame box. Neither changes the
  // candidates, only how many spheres reach the pair test. Both are evaluated in this body's
  // frame, where its spheres are fixed columns (Shape::groups): first for each group, from its
  // bounds (a ball and a box of its spheres), then for the spheres of the groups that pass,
  // eight at a time without branches; the survivors are marked in contact-sphere order and
  // compacted. The box test is in the other body's frame,
  // which its turn moves under this sphere: by up to its bound (needs_rebuild) times (R + r) / R,
  // R its bounding radius, at the distance R + r where this sphere would touch it; hence the
  // margin r / R beyond the skin.
  auto cull = [&](int body, const Quat& q_body, const Shape& self, const Quat& q_other, const Vec3& centre_to_other,
                  const Shape& other, std::vector<int>& kept) {
    kept.clear();
    const int begin = frames.first[body], count = frames.first[body + 1] - begin;
    if (count == 1) {  // one sphere: the pair test decides
      kept.push_back(begin);
      return;
    }
    const Mat3 rb = q_body.toRotationMatrix();
    const Vec3 c = rb.transpose() * centre_to_other;                 // the other's centre, this frame
    const Mat3 m = q_other.conjugate().toRotationMatrix() * rb;      // this frame -> the other's
    const double m00 = m(0, 0), m01 = m(0, 1), m02 = m(0, 2), m10 = m(1, 0), m11 = m(1, 1), m12 = m(1, 2),
                 m20 = m(2, 0), m21 = m(2, 1), m22 = m(2, 2);
    const double cx = c.x(), cy = c.y(), cz = c.z();
    const double ball0 = other.bounding_radius + skin_, grow = 1.0 + skin_ / other.bounding_radius;
    const double hx = other.half_extent.x() + skin_, hy = other.half_extent.y() + skin_,
                 hz = other.half_extent.z() + skin_;
    // One verdict per lane, eight lanes: a ball of radius `reach` about (x, y, z) within the
    // skin of the other's bounding sphere, and its point within the other's box widened by the
    // skin, `margin` x grow and, with a box of half extents (ex, ey, ez) about the point, that
    // box's shadow sum_b |M_ab| e_b on each of the other's axes. For a sphere: reach = margin =
    // r and no box. For a group (geometry/sphere_groups.hpp): a sphere k lies within radius_g -
    // r_k of the centre G, so |c_k - c| < R + skin + r_k needs |G - c| < R + skin + radius_g;
    // and its centre's image differs from G's along axis a by at most the shadow, with r_k grow
    // <= largest_g grow: reach = radius_g, margin = largest_g.
    const double a00 = std::abs(m00), a01 = std::abs(m01), a02 = std::abs(m02), a10 = std::abs(m10),
                 a11 = std::abs(m11), a12 = std::abs(m12), a20 = std::abs(m20), a21 = std::abs(m21),
                 a22 = std::abs(m22);
    auto test = [&]<bool boxed>(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                                const double* __restrict reach, const double* __restrict margin,
                                const double* __restrict ex, const double* __restrict ey,
                                const double* __restrict ez, std::int64_t* __restrict out) {
      for (int l = 0; l < sphere_group_width; ++l) {
        const double fx = x[l] - cx, fy = y[l] - cy, fz = z[l] - cz;
        const double ball = ball0 + reach[l], limit = margin[l] * grow;
        const double yx = m00 * fx + m01 * fy + m02 * fz;
        const double yy = m10 * fx + m11 * fy + m12 * fz;
        const double yz = m20 * fx + m21 * fy + m22 * fz;
        double sx = 0.0, sy = 0.0, sz = 0.0;
        if constexpr (boxed) {
          sx = a00 * ex[l] + a01 * ey[l] + a02 * ez[l];
          sy = a10 * ex[l] + a11 * ey[l] + a12 * ez[l];
          sz = a20 * ex[l] + a21 * ey[l] + a22 * ez[l];
        }
        out[l] = (fx * fx + fy * fy + fz * fz < ball * ball) & (std::abs(yx) < hx + limit + sx) &
                 (std::abs(yy) < hy + limit + sy) & (std::abs(yz) < hz + limit + sz);
      }
    };
    const SphereGroups& g = self.groups;
    // Verdicts per contact sphere, in words of 8, and one more: the padding slots' (count).
    const int padded = (count + 7) & ~7, marks = std::max(padded, count + 1);
    if (cull_pass_.size() < static_cast<std::size_t>(marks)) cull_pass_.resize(marks);
    unsigned char* pass = cull_pass_.data();
    std::fill(pass, pass + marks, 0);
    std::int64_t lanes[sphere_group_width], group_lanes[sphere_group_width];  // 64-bit: one vector width
    for (std::size_t g0 = 0; g0 < g.gx.size(); g0 += sphere_group_width) {
      test.template operator()<true>(&g.gx[g0], &g.gy[g0], &g.gz[g0], &g.radius[g0], &g.largest[g0], &g.ex[g0],
                                     &g.ey[g0], &g.ez[g0], group_lanes);
      for (int l = 0; l < sphere_group_width; ++l) {
        if (!group_lanes[l]) continue;
        const std::size_t s0 = (g0 + l) * sphere_group_width;
        test.template operator()<false>(&g.x[s0], &g.y[s0], &g.z[s0], &g.r[s0], &g.r[s0], nullptr, nullptr, nullptr,
                                        lanes);
        for (int k = 0; k < sphere_group_width; ++k) pass[g.contact[s0 + k]] |= lanes[k];  // no branch
      }
    }
    pass[count] = 0;
    kept.resize(padded);
    int n = 0;
    for (int k = 0; k < padded; k += 8) {  // most words are all misses
      std::uint64_t word;
      std::memcpy(&word, pass + k, 8);
      if (!word) continue;
      for (int l = k; l < k + 8; ++l) {
        kept[n] = begin + l;
        n += pass[l];
      }
    }
    kept.resize(n);
  };
  for (std::size_t p = 0; p < body_pairs.size(); ++p) {
    const BodyPair& bp = body_pairs[p];
    const Shape& si = state.shapes[bodies.shape[bp.i]];
    const Shape& sj = state.shapes[bodies.shape[bp.j]];
    const Vec3 d = images.minimum_image(bodies.position[bp.i] - bodies.position[bp.j]);
    if (frames.first[bp.i + 1] - frames.first[bp.i] == 1 && frames.first[bp.j + 1] - frames.first[bp.j] == 1) {
      // One sphere each (the cull keeps it): the pair test below on those two, the same operations.
      const int a = frames.first[bp.i], b = frames.first[bp.j];
      const SphereOffset &oa = frames.offset[a], &ob = frames.offset[b];
      const double dx = d.x() + oa.x - ob.x, dy = d.y() + oa.y - ob.y, dz = d.z() + oa.z - ob.z;
      const double cut = oa.radius + (ob.radius + skin_);
      if (dx * dx + dy * dy + dz * dz < cut * cut) {
        sphere_a.push_back(a);
        sphere_b.push_back(b);
        pair_of.push_back(static_cast<std::int32_t>(p));
      }
      continue;
    }
    const Quat& qi = bodies.orientation[bp.i];
    const Quat& qj = bodies.orientation[bp.j];
    cull(bp.i, qi, si, qj, -d, sj, near_i_);  // j's centre seen from i is at -d
    cull(bp.j, qj, sj, qi, d, si, near_j_);
    if (near_i_.empty() || near_j_.empty()) continue;
    // The pair test, r_a + r_b + skin, with j's kept spheres as columns.
    // Padded to whole vectors of 8 with spheres too far to pass, so that the test is a few
    // full-width steps even for the many pairs with only a handful of spheres kept.
    const std::size_t nb = near_j_.size(), nb8 = (nb + 7) & ~std::size_t{7};
    near_x_.resize(nb8), near_y_.resize(nb8), near_z_.resize(nb8), near_r_.resize(nb8);
    for (std::size_t q = 0; q < nb; ++q) {
      const SphereOffset& ob = frames.offset[near_j_[q]];
      near_x_[q] = ob.x, near_y_[q] = ob.y, near_z_[q] = ob.z, near_r_[q] = ob.radius + skin_;
    }
    for (std::size_t q = nb; q < nb8; ++q) near_x_[q] = near_y_[q] = near_z_[q] = sphere_group_far, near_r_[q] = 0.0;
    if (pair_pass_.size() < nb8) pair_pass_.resize(nb8);
    const double *__restrict bx = near_x_.data(), *__restrict by = near_y_.data(), *__restrict bz = near_z_.data(),
                 *__restrict br = near_r_.data();
    std::int64_t* __restrict pass = pair_pass_.data();
    for (int a : near_i_) {
      const SphereOffset& oa = frames.offset[a];
      const double ax = d.x() + oa.x, ay = d.y() + oa.y, az = d.z() + oa.z, ra = oa.radius;
      std::int64_t any = 0;
      for (std::size_t q = 0; q < nb8; ++q) {
        const double dx = ax - bx[q], dy = ay - by[q], dz = az - bz[q], cut = ra + br[q];
        pass[q] = dx * dx + dy * dy + dz * dz < cut * cut;
        any |= pass[q];
      }
      if (!any) continue;
      for (std::size_t q = 0; q < nb; ++q) {
        if (!pass[q]) continue;
        sphere_a.push_back(a);
        sphere_b.push_back(near_j_[q]);
        pair_of.push_back(static_cast<std::int32_t>(p));
      }
    }
  }
  spring.assign(sphere_a.size(), Vec3::Zero());
  last_touch.assign(sphere_a.size(), -1);
  std::vector<char>& named = named_;  // a mark per sphere, then in order: no sort
  named.assign(frames.offset.size(), 0);
  for (std::size_t c = 0; c < sphere_a.size(); ++c) named[sphere_a[c]] = named[sphere_b[c]] = 1;
  listed_spheres.clear();
  for (std::size_t k = 0; k < named.size(); ++k)
    if (named[k]) listed_spheres.push_back(static_cast<int>(k));
  // The new list is sorted by (pair, a, b) and pairs by id, which is the key order (contact
  // spheres are in ascending shape order): one merge walk finds the carried springs. Should a
  // list ever not be in key order, the walk misses some, and a search per candidate decides.
  std::size_t restored = 0;
  if (!carried.empty()) {
    std::size_t next = 0;
    for (std::size_t c = 0; c < sphere_a.size() && next < carried.size(); ++c) {
      const SpringKey key = key_of(state, frames, c);
      while (next < carried.size() && carried[next].first < key) ++next;
      if (next < carried.size() && carried[next].first == key) {
        spring[c] = carried[next].second;
        last_touch[c] = carried_touch;
        ++restored, ++next;
      }
    }
  }
  if (restored != wanted) {
    restored = 0;
    for (std::size_t c = 0; c < sphere_a.size() && restored < carried.size(); ++c) {
      const SpringKey key = key_of(state, frames, c);
      auto it = std::lower_bound(carried.begin(), carried.end(), key,
                                 [](const auto& e, const SpringKey& k) { return e.first < k; });
      if (it != carried.end() && it->first == key) {
        spring[c] = it->second;
        last_touch[c] = carried_touch;
        ++restored;
      }
    }
  }
  if (restored != wanted)
    throw Error("contact list", "a touching pair was lost in a rebuild: the skin criterion failed");

  built_unwrapped_.resize(bodies.size());
  built_orientation_ = bodies.orientation;
  for (std::size_t b = 0; b < bodies.size(); ++b) built_unwrapped_[b] = unwrapped_position(state.box, bodies, b);
  built_length_ = state.box.length;
  built_tilt_ = state.box.tilt_xy;
  built_centre_y_ = state.box.lo.y() + 0.5 * state.box.length.y();
  moves_.start(built_tilt_);
  ++builds_;
}

std::pair<double, double> largest_two_centre_moves(const Box& box, const Bodies& bodies, const std::vector<Vec3>& built_at,
                                                   std::size_t count, double strain, double centre_y) {
  constexpr std::size_t width = 8;
  double top[width] = {}, next[width] = {};
  const double* x = bodies.position.data()->data();
  const int* image = bodies.image.data()->data();
  const double* built = built_at.data()->data();
  const double lx = box.length.x(), ly = box.length.y(), lz = box.length.z(), tilt = box.tilt_xy;
  const auto squared_move = [&](std::size_t b) {
    const double ux = x[3 * b] + (image[3 * b] * lx + image[3 * b + 1] * tilt);
    const double uy = x[3 * b + 1] + image[3 * b + 1] * ly;
    const double uz = x[3 * b + 2] + image[3 * b + 2] * lz;
    const double dx = (ux - built[3 * b]) - strain * (built[3 * b + 1] - centre_y);
    const double dy = uy - built[3 * b + 1], dz = uz - built[3 * b + 2];
    return dx * dx + dy * dy + dz * dz;
  };
  const std::size_t n = std::min(count, built_at.size());
  std::size_t b = 0;
  for (; b + width <= n; b += width)
    for (std::size_t l = 0; l < width; ++l) keep_top_two(top[l], next[l], squared_move(b + l));
  for (; b < n; ++b) keep_top_two(top[0], next[0], squared_move(b));
  double first = 0.0, second = 0.0;
  for (std::size_t l = 0; l < width; ++l) keep_top_two(first, second, top[l]);
  for (std::size_t l = 0; l < width; ++l) keep_top_two(first, second, next[l]);  // (each below `first`)
  return {std::sqrt(first), std::sqrt(second)};
}

AffineRebuildTest affine_rebuild_test(const Box& box, double built_tilt, double skin, const std::vector<Shape>& shapes) {
  // In a box of unchanged lengths, sheared or not: the moves less the affine ones of the
  // shear, so that a homogeneous flow does not rebuild the list by itself. With u a body's
  // centre unwrapped at the current tilt (continuous across y), B its value at the build, the
  // strain e = (tilt - built tilt) / Ly and c the box's centre along y, take
  // N = u - B - e (B_y - c) x. A pair's separation (i to an image of j, the same lattice
  // vector since the build) changes by N_i - N_j + e s_y x, s its separation at the build, and
  // |s_y| <= |s_y now| + |N_i| + |N_j| (the affine moves are along x): a pair not listed
  // (|s| > r_i + r_j + skin at the build) that touches now (|s| < r_i + r_j <= 2 R) has
  // (1 + |e|)(|N_i| + |N_j|) + 2 |e| R > skin. Without a tilt's change, e = 0 and N is the
  // plain move. Between measurements, a drift and a tilt's change add to a body's N at most
  // its coordinate move (MoveBound::add_drift) and 1.5 |tilt change| (MoveBound::note_wrap:
  // the change is (image.y - built image.y) dtilt - dtilt (B_y - c) / Ly, each body within half
  // the box of c at the build and never a box length from it in y while the list holds).
  double largest_radius = 0.0;
  for (const Shape& shape : shapes) largest_radius = std::max(largest_radius, shape.bounding_radius);
  const double strain = (box.tilt_xy - built_tilt) / box.length.y();
  return {strain, (skin - 2.0 * std::abs(strain) * largest_radius) / (1.0 + std::abs(strain))};
}

std::pair<double, double> largest_two_move_bounds(const Box& at_build, const std::vector<Shape>& shapes,
                                                  const Bodies& bodies, const std::vector<Vec3>& built_at,
                                                  const std::vector<Quat>& built_orientation, std::size_t count) {
  double first = 0.0, second = 0.0;
  for (std::size_t b = 0; b < count; ++b) {
    const Shape& shape = shapes[bodies.shape[b]];
    const double squared = (unwrapped_position(at_build, bodies, b) - built_at[b]).squaredNorm();
    if (shape.orientation_free && squared <= second * second) continue;  // (most spheres: no root)
    const double moved = move_bound(shape, std::sqrt(squared), bodies.orientation[b], built_orientation[b]);
    if (moved > first) {
      second = first;
      first = moved;
    } else if (moved > second) {
      second = moved;
    }
  }
  return {first, second};
}

bool ContactList::needs_rebuild(const SystemState& state) const {
  const Bodies& bodies = state.bodies;
  if (built_unwrapped_.size() != bodies.size()) return true;
  if (all_orientation_free(state.shapes) && state.box.length == built_length_) {
    // (affine_rebuild_test; measured only when the bound since the last measurement could
    // reach the limit.)
    moves_.check_noted(state.box.tilt_xy);
    const AffineRebuildTest test = affine_rebuild_test(state.box, built_tilt_, skin_, state.shapes);
    const double moves = moves_.bound_or_measure(true, test.limit, [&] {
      const auto [first, second] =
          largest_two_centre_moves(state.box, bodies, built_unwrapped_, bodies.size(), test.strain, built_centre_y_);
      return first + second;
    });
    return moves > test.limit;
  }
  // (Measured every step; the bound, which the box's own change does not bound, is forgotten.)
  moves_.forget();
  const RebuildMoves moves = moves_since_build(state.box, built_length_, built_tilt_, skin_, state.shapes, bodies,
                                               built_unwrapped_, built_orientation_, bodies.size());
  return moves.first + moves.second > moves.limit;
}

RebuildMoves moves_since_build(const Box& box, const Vec3& built_length, double built_tilt, double skin,
                               const std::vector<Shape>& shapes, const Bodies& bodies,
                               const std::vector<Vec3>& built_unwrapped, const std::vector<Quat>& built_orientation,
                               std::size_t count) {
  const double box_change = (box.length - built_length).cwiseAbs().maxCoeff() + std::abs(box.tilt_xy - built_tilt);
  const Box at_build = box_at_built_tilt(box, built_tilt);
  // A pair closes by at most the sum of its two bodies' bounds (move_bound; a centred sphere's
  // is its centre's move), so the two largest of different bodies decide.
  const auto [first, second] =
      all_orientation_free(shapes)
          ? largest_two_centre_moves(at_build, bodies, built_unwrapped, count)
          : largest_two_move_bounds(at_build, shapes, bodies, built_unwrapped, built_orientation, count);
  return {first, second, skin - box_change};
}

std::vector<ContactSpring> ContactList::touching_springs(const SystemState& state, const SphereFrames& frames,
                                                         std::int64_t step) const {
  std::vector<ContactSpring> out;
  touching_springs(state, frames, step, out, true);
  return out;
}

void sort_springs(std::vector<ContactSpring>& springs) {
  const auto before = [](const ContactSpring& a, const ContactSpring& b) {
    return std::tie(a.body_i, a.body_j, a.sphere_i, a.sphere_j) <
           std::tie(b.body_i, b.body_j, b.sphere_i, b.sphere_j);
  };
  // (A serial list is in key order already: then one pass, not a sort.)
  if (!std::is_sorted(springs.begin(), springs.end(), before)) std::sort(springs.begin(), springs.end(), before);
}

void ContactList::touching_springs(const SystemState& state, const SphereFrames& frames, std::int64_t step,
                                   std::vector<ContactSpring>& out, bool canonical) const {
  out.clear();
  for (std::size_t c = 0; c < sphere_a.size(); ++c) {
    if (last_touch[c] != step) continue;
    const BodyPair& bp = body_pairs[pair_of[c]];
    std::int64_t bi = state.bodies.id[bp.i], bj = state.bodies.id[bp.j];
    std::int32_t si = frames.sphere_in_shape[sphere_a[c]], sj = frames.sphere_in_shape[sphere_b[c]];
    out.push_back({bi, bj, si, sj, spring[c]});
  }
  if (canonical) sort_springs(out);
}

void ContactList::restore_springs(const SystemState& state, const SphereFrames& frames,
                                  const std::vector<ContactSpring>& springs, std::int64_t step) {
  std::vector<std::pair<SpringKey, Vec3>> wanted;
  for (const ContactSpring& s : springs) wanted.push_back({{s.body_i, s.body_j, s.sphere_i, s.sphere_j}, s.spring});
  std::sort(wanted.begin(), wanted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t found = 0;
  for (std::size_t c = 0; c < sphere_a.size(); ++c) {
    const SpringKey key = key_of(state, frames, c);
    auto it = std::lower_bound(wanted.begin(), wanted.end(), key,
                               [](const auto& e, const SpringKey& k) { return e.first < k; });
    if (it != wanted.end() && it->first == key) {
      spring[c] = it->second;
      last_touch[c] = step;
      ++found;
    }
  }
  if (found != wanted.size())
    throw Error("contact history", std::to_string(wanted.size() - found) +
                                       " stored springs belong to sphere pairs that are not in reach");
}

}  // namespace superdem
