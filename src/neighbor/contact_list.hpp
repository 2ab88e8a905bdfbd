#pragma once
/// Candidate sphere pairs between different bodies, found in two levels and kept between
/// rebuilds (a Verlet list with skin):
///  1. body pairs whose bounding spheres come within the skin (cell binning of body centres);
///  2. for each such pair, the sphere pairs within r_a + r_b + skin, after culling each body's
///     spheres against the other body's bounding ball and box in that body's frame (cheap for
///     cube-like shapes, whose box is tight); the cull tests each shape's groups of eight spheres
///     (Shape::groups) by their bounds first, and a group's spheres only when those pass.
///
/// Guarantee: between rebuilds, every sphere pair that touches is in the list, as long as
/// needs_rebuild() is honoured: it fires when the two largest displacement bounds of different
/// bodies since the build, plus the change of the box lengths and tilt, exceed the skin. A
/// body's bound is its centre's displacement (unwrapped at the tilt of the build:
/// box_at_built_tilt) plus, unless it is a centred sphere, its turn's
/// sweep at its bounding radius R. (For centred spheres in a box of unchanged lengths, the
/// moves are taken less a shear's affine ones, with a term for the strain instead of the tilt's
/// change: needs_rebuild.) The culls test another body's sphere (radius r) in this
/// body's frame, which the turn moves under it by up to (R + r) / R of that sweep where it
/// would touch: their box margin is the skin times 1 + r / R (until 2026-12-21 it was the skin,
/// short by r / R of this body's bound, up to 0.7 of it for the s = 6 clumps' central sphere).
///
/// Order: in a body pair, i is the body with the smaller global id; body pairs are sorted by
/// (id_i, id_j) and candidates by (body pair, sphere a, sphere b). Forces are accumulated in
/// that order, and non-touching candidates contribute nothing, so the forces do not depend on
/// when the list was rebuilt, nor on the order of the bodies in memory: a rank of the parallel
/// engine (src/parallel/) that holds a body and all its neighbours sums its force in exactly the
/// serial order. (In the serial engine slots are in id order, so this is also slot order.)
///
/// Scope: a build may be restricted to the pairs with at least one body in an `owned` mask (per
/// slot); the other bodies are ghosts, present only as partners (src/parallel/).
#include <cstdint>
#include <numbers>
#include <tuple>
#include <utility>
#include <vector>

#include "math/quaternion.hpp"
#include "neighbor/sphere_frames.hpp"
#include "state/system_state.hpp"

namespace superdem {

/// (Eight bytes: the force pass's scan reads a candidate's pair every step; its effective mass,
/// which only the law of more than one shape reads, is ContactList::pair_m_eff.)
struct BodyPair {
  int i, j;          ///< body slots, id[i] < id[j]
};

/// How far any contact sphere of a body can have moved since the list was built, given its
/// centre's move: plus its turn's sweep at its bounding radius, unless it is a centred sphere
/// (Shape::orientation_free), whose turn moves none of its surface.
inline double move_bound(const Shape& shape, double centre_move, const Quat& orientation, const Quat& built) {
  if (shape.orientation_free) return centre_move;
  return centre_move + rotation_displacement_bound(orientation, built, shape.bounding_radius);
}

/// Keeps `d` among the two largest, `first` >= `second`, branch-free (so that loops of it run by
/// whole vectors).
inline void keep_top_two(double& first, double& second, double d) {
  second = std::max(second, std::min(first, d));
  first = std::max(first, d);
}

/// The two largest centre moves of different bodies among the first `count` since their
/// unwrapped positions `built_at`, for centred spheres (their bound is the centre's move): the
/// roots of the two largest squared moves. Eight lanes each keep their two largest, branch-free,
/// so that the loop runs by whole vectors; the two largest of the sixteen are those of all.
/// unwrapped_position's arithmetic, on the flat arrays. With `strain`, each move less the
/// affine one of a homogeneous shear, strain (built_at.y - centre_y) along x (ContactList's
/// sheared rebuild test).
std::pair<double, double> largest_two_centre_moves(const Box& box, const Bodies& bodies, const std::vector<Vec3>& built_at,
                                                   std::size_t count, double strain = 0.0, double centre_y = 0.0);

/// The rebuild test of centred spheres in a box of unchanged lengths, sheared or not
/// (ContactList::needs_rebuild; the reasoning is in the function): the strain since the build,
/// and the limit that the two largest moves less the shear's affine ones (largest_two_centre_moves
/// with that strain), summed, must not pass.
struct AffineRebuildTest {
  double strain, limit;
};
AffineRebuildTest affine_rebuild_test(const Box& box, double built_tilt, double skin, const std::vector<Shape>& shapes);

/// The two largest move bounds (move_bound) of different bodies among the first `count` since
/// their unwrapped positions `built_at` (in `at_build`, the box at the build's tilt) and
/// orientations: a pair closes by at most the sum of its two bodies' bounds.
std::pair<double, double> largest_two_move_bounds(const Box& at_build, const std::vector<Shape>& shapes,
                                                  const Bodies& bodies, const std::vector<Vec3>& built_at,
                                                  const std::vector<Quat>& built_orientation, std::size_t count);

/// The rebuild test outside affine_rebuild_test's case (a box whose lengths changed, or bodies
/// that turn): the two largest moves of the first `count` bodies since the build, at the
/// build's tilt (centred spheres by their centres' moves, other bodies by their move bounds),
/// and the limit their sum must not pass, the skin less the box's change since the build.
struct RebuildMoves {
  double first, second, limit;
};
RebuildMoves moves_since_build(const Box& box, const Vec3& built_length, double built_tilt, double skin,
                               const std::vector<Shape>& shapes, const Bodies& bodies,
                               const std::vector<Vec3>& built_unwrapped, const std::vector<Quat>& built_orientation,
                               std::size_t count);

/// The largest |coordinate| of a point in the box (its rounding scale, for MoveBound).
inline double coordinate_scale(const Box& box) {
  return (box.lo.cwiseAbs() + box.length).maxCoeff() + std::abs(box.tilt_xy);
}

/// A running upper bound on a measured centre move (one body's, or the sum of two bodies'),
/// for centred spheres in a box of unchanged lengths: the last measurement plus, for each drift since,
/// `terms` times sqrt(3) times the drift's largest coordinate move (a centre moves by at most
/// sqrt(3) times its largest coordinate move). A rebuild test asks skip() first and measures
/// only when the bound could reach its limit, so it decides exactly as if it had measured every
/// step: it skips only where the measurement would have said "no rebuild".
///
/// Safety: skip() answers only after a drift was noted since the last test, and never after
/// forget(); a caller that moves bodies otherwise (by hand, a box scaling) must forget(). A new
/// list starts forgotten: its first test measures. A sheared box's tilt may change: the moves
/// are taken less the shear's affine ones, unwrapped at the current tilt, which a tilt's change
/// moves by at most 1.5 |change| a body (note_wrap); a crossing of y at another tilt than the
/// build's forgets (note_wrap; needed when the moves were unwrapped at the build's tilt, which a
/// crossing then jumped, and kept: it only makes the test measure).
///
/// Rounding: a drift moves a coordinate x by dt v_k to within half an ulp of x, which
/// add_drift adds (an ulp of `coordinate_scale`, the largest |x| in the box); a measurement is
/// within a few ulps of the unwrapped positions (about 1e-12 after 1e4 box lengths of travel),
/// which the margin of 1e-6 of the limit covers; after 1000 drifts it measures again.
class MoveBound {
 public:
  explicit MoveBound(double terms) : terms_(terms) {}
  void measured(double value) { base_ = value, growth_ = 0.0, drifts_ = 0, noted_ = false, known_ = true; }
  void forget() { known_ = false; }
  void add_drift(double largest_coordinate_move, double coordinate_scale) {
    growth_ += std::numbers::sqrt3 * (largest_coordinate_move + 0x1p-52 * coordinate_scale);
    ++drifts_;
    noted_ = true;
  }
  /// True when the bound is known, a drift was noted since the last test, and the bound is
  /// below `limit` by the margin (a measurement would be below too); then value() is the bound.
  bool skip(double limit) {
    if (!known_ || !noted_ || drifts_ >= 1000 || !(value() < limit * (1.0 - 1e-6))) return false;
    noted_ = false;
    return true;
  }
  double value() const { return base_ + terms_ * growth_; }
  /// After the tilt's change and the wrap: whether a body crossed y (wrap_into_box) and the
  /// tilt now. A crossing at a tilt other than the build's jumps a move unwrapped at the build's
  /// tilt, so the bound is forgotten; the tilt's change since the last note, where the moves are
  /// taken less the shear's affine ones (ContactList::needs_rebuild), changes a body's by at most
  /// 1.5 |change|.
  void note_wrap(bool crossed_y, double tilt, double built_tilt) {
    if (crossed_y && tilt != built_tilt) forget();
    growth_ += 1.5 * std::abs(tilt - noted_tilt_);
    noted_tilt_ = tilt;
  }
  /// A new list, built at `tilt`: its first test measures.
  void start(double tilt) { forget(), noted_tilt_ = tilt; }
  /// Before a test at `tilt`: a tilt that no note_wrap saw is not bounded, so forget.
  void check_noted(double tilt) {
    if (tilt != noted_tilt_) forget();
  }
  /// What a rebuild test compares with its limit: the bound when skip(limit) allows it in a box
  /// of unchanged lengths, else `measure()`, remembered as the new base (forgotten in a box whose
  /// lengths changed, where the measurement carries the box's own change).
  template <class Measure>
  double bound_or_measure(bool lengths_unchanged, double limit, Measure&& measure) {
    if (lengths_unchanged && skip(limit)) return value();
    const double measurement = measure();
    if (lengths_unchanged) {
      measured(measurement);
    } else {
      forget();
    }
    return measurement;
  }

 private:
  double terms_;
  double base_ = 0.0, growth_ = 0.0;
  double noted_tilt_ = 0.0;  ///< the tilt at the last note_wrap (or start)
  int drifts_ = 0;
  bool noted_ = false, known_ = false;
};

class ContactList {
 public:
  explicit ContactList(double skin = 0.05) : skin_(skin) {}

  double skin() const { return skin_; }

  /// Rebuilds both levels from the current state; carries the tangential springs of the
  /// candidates that touched at the force evaluation `previous_evaluation` over to the new list.
  void build(const SystemState& state, const SphereFrames& frames, std::int64_t previous_evaluation);
  /// Rebuilds both levels over the pairs with at least one body in `owned` (every pair when
  /// null) and installs `carried` (touching springs keyed by ids, any order) as having touched
  /// at `carried_touch`. Every carried spring of a pair in scope must find its candidate (else
  /// the skin criterion failed: an error); springs of pairs out of scope are dropped.
  void build(const SystemState& state, const SphereFrames& frames, const std::vector<ContactSpring>& carried,
             std::int64_t carried_touch, const std::vector<char>* owned);

  bool needs_rebuild(const SystemState& state) const;
  /// What moved the bodies since the last test (see MoveBound): a drift whose largest
  /// coordinate move was `largest_coordinate_move` in `box`, or anything else (forget_moves).
  void note_drift(double largest_coordinate_move, const Box& box) {
    moves_.add_drift(largest_coordinate_move, coordinate_scale(box));
  }
  void forget_moves() { moves_.forget(); }
  /// After the tilt's change and the wrap: whether a body crossed y (wrap_into_box;
  /// MoveBound::note_wrap).
  void note_wrap(bool crossed_y, const Box& box) { moves_.note_wrap(crossed_y, box.tilt_xy, built_tilt_); }

  /// Largest periodic reach the list needs: half the box must exceed it (checked at start-up).
  double required_reach(const SystemState& state) const;

  std::int64_t builds() const { return builds_; }
  /// Whether the last build found its body pairs by cells (false: it compared every pair, for
  /// few bodies or fewer than 3 cells along an axis, or 4 along x in a tilted box).
  bool last_build_binned() const { return binned_; }

  // The list itself (read and written by the force pass).
  std::vector<BodyPair> body_pairs;
  std::vector<double> pair_m_eff;       ///< per body pair: the effective mass of its two bodies
  std::vector<std::int32_t> sphere_a;   ///< global contact-sphere index on body i
  std::vector<std::int32_t> sphere_b;   ///< global contact-sphere index on body j
  std::vector<std::int32_t> pair_of;    ///< index into body_pairs
  std::vector<Vec3> spring;             ///< tangential spring xi
  std::vector<std::int64_t> last_touch; ///< step at which the pair last touched (-1: never)
  /// Every contact sphere a candidate names, sorted and unique: until the next build these are
  /// the only sphere offsets the force pass reads between bodies (SphereFrames::update_listed).
  std::vector<int> listed_spheres;

  /// The springs of candidates that touched at `step`, keyed by global ids (for checkpoints),
  /// in their canonical order (sort_springs).
  std::vector<ContactSpring> touching_springs(const SystemState& state, const SphereFrames& frames,
                                              std::int64_t step) const;
  /// The same into `out`, reusing its storage; in list order unless `canonical`.
  void touching_springs(const SystemState& state, const SphereFrames& frames, std::int64_t step,
                        std::vector<ContactSpring>& out, bool canonical) const;
  /// Installs springs (keyed by ids) as having touched at `step`; unknown keys are an error.
  void restore_springs(const SystemState& state, const SphereFrames& frames,
                       const std::vector<ContactSpring>& springs, std::int64_t step);

 private:
  /// Key of a sphere pair by global identities, for carrying springs across rebuilds.
  struct SpringKey {
    std::int64_t body_i, body_j;
    std::int32_t sphere_i, sphere_j;
    auto tie() const { return std::tie(body_i, body_j, sphere_i, sphere_j); }
    bool operator<(const SpringKey& o) const { return tie() < o.tie(); }
    bool operator==(const SpringKey& o) const { return tie() == o.tie(); }
  };
  /// The key of candidate c (its bodies' ids, its spheres within their shapes).
  SpringKey key_of(const SystemState& state, const SphereFrames& frames, std::size_t c) const {
    const BodyPair& bp = body_pairs[pair_of[c]];
    return {state.bodies.id[bp.i], state.bodies.id[bp.j], frames.sphere_in_shape[sphere_a[c]],
            frames.sphere_in_shape[sphere_b[c]]};
  }
  void build_body_pairs(const SystemState& state, const std::vector<char>* owned);
  bool bin_pairs(const SystemState& state, const Eigen::Vector3i& cells, const std::vector<char>* owned);
  /// Both levels, carrying the springs in carried_ (keyed by ids, any order).
  void build_carrying(const SystemState& state, const SphereFrames& frames, std::int64_t carried_touch,
                      const std::vector<char>* owned);
  void sort_body_pairs(const Bodies& bodies);
  double skin_;
  std::int64_t builds_ = 0;
  std::vector<Vec3> built_unwrapped_;
  std::vector<Quat> built_orientation_;
  Vec3 built_length_ = Vec3::Zero();
  double built_tilt_ = 0.0;
  double built_centre_y_ = 0.0;  ///< the box's centre along y at the build (the affine moves')
  bool binned_ = false;
  // Centred spheres' two largest moves since the build (first + second), bounded between
  // measurements: a cache of needs_rebuild, which measures when the bound is not enough.
  mutable MoveBound moves_{2.0};
  // Scratch of bin_pairs, kept between builds (no allocation per build): the centres and their
  // images in the layer, in cell order as columns (centre, bounding radius, id, owned, slot);
  // each body's cell and own entry; a body's hits.
  struct BinEntry {
    Vec3 centre;
    int cell, slot;
    bool home;  ///< the body's own reduced centre, not an image
  };
  std::vector<BinEntry> bin_entries_;
  std::vector<int> bin_cell_, bin_home_, bin_start_, bin_slot_, bin_hits_;
  std::vector<double> bin_x_, bin_y_, bin_z_, bin_radius_;
  std::vector<std::int64_t> bin_id_, bin_owned_;
  std::vector<int> sort_rank_, sort_slots_, sort_start_;
  // Scratch of build: the springs to carry (by key), the spheres named by the list.
  std::vector<std::pair<SpringKey, Vec3>> carried_;
  std::vector<char> named_;
  std::vector<BodyPair> sort_pairs_;
  // Scratch of the sphere level: the culls' verdicts, each body's kept spheres (global indices)
  // and body j's kept spheres as columns (x - d, y - d, z - d, r) for the pair test.
  std::vector<unsigned char> cull_pass_;
  std::vector<std::int64_t> pair_pass_;
  std::vector<int> near_i_, near_j_;
  std::vector<double> near_x_, near_y_, near_z_, near_r_;
};

/// Puts springs in the canonical order of SystemState::contact_history: by (body_i, body_j,
/// sphere_i, sphere_j).
void sort_springs(std::vector<ContactSpring>& springs);

}  // namespace superdem
