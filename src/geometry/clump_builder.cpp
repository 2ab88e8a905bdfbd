#include "geometry/clump_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <queue>
#include <vector>

#include "geometry/cube_symmetry.hpp"
#include "geometry/superball.hpp"
#include "geometry/union_volume.hpp"
#include "io/error.hpp"

namespace superdem {

namespace {

/// The stratum of the chamber 0 <= z <= y <= x a generator lives on, which fixes its orbit size.
enum class OrbitType {
  origin,
  axis,
  face_diagonal,
  body_diagonal,
  mirror_z0,
  mirror_yz,
  mirror_xy,
  general
};

int orbit_size(OrbitType t) {
  switch (t) {
    case OrbitType::origin:
      return 1;
    case OrbitType::axis:
      return 6;
    case OrbitType::face_diagonal:
      return 12;
    case OrbitType::body_diagonal:
      return 8;
    case OrbitType::general:
      return 48;
    default:
      return 24;
  }
}

int degrees_of_freedom(OrbitType t) {
  switch (t) {
    case OrbitType::origin:
      return 0;
    case OrbitType::axis:
    case OrbitType::face_diagonal:
    case OrbitType::body_diagonal:
      return 1;
    case OrbitType::general:
      return 3;
    default:
      return 2;
  }
}

/// Generator centre from its stratum coordinates, clamped into the stratum's closed region.
Vec3 stratum_point(OrbitType t, const std::array<double, 3>& p) {
  const double u = std::abs(p[0]);
  const double v = std::min(std::abs(p[1]), u);
  const double w = std::min(std::abs(p[2]), v);
  switch (t) {
    case OrbitType::origin:
      return Vec3::Zero();
    case OrbitType::axis:
      return {u, 0, 0};
    case OrbitType::face_diagonal:
      return {u, u, 0};
    case OrbitType::body_diagonal:
      return {u, u, u};
    case OrbitType::mirror_z0:
      return {u, v, 0};
    case OrbitType::mirror_yz:
      return {u, v, v};
    case OrbitType::mirror_xy:
      return {u, u, v};
    case OrbitType::general:
      return {u, v, w};
  }
  return Vec3::Zero();
}

struct Orbit {
  OrbitType type;
  std::array<double, 3> params;
  Vec3 centre;
  double radius;
};

/// Spheres are kept a hair inside: the inscribed radius is accurate to ~1e-14 a, the margin
/// 1e-10 relative makes containment robust to that. A sphere (s = 2) is exact, no margin.
double safe_radius(const Vec3& centre, double s, double a) {
  const double r = superball_inscribed_radius(centre, s, a);
  return s == 2.0 ? r : r * (1.0 - 1e-10);
}

Orbit make_orbit(OrbitType t, const std::array<double, 3>& p, double s, double a) {
  const Vec3 c = stratum_point(t, p);
  return {t, p, c, safe_radius(c, s, a)};
}

/// A regular sampling of a region, with coverage flags, for the greedy's gain estimates.
/// Chamber mode: cell centres ((i+½)δ, (j+½)δ, (k+½)δ) with i >= j >= k, weighted by the
/// fraction of the cell inside the chamber. Whole mode: every cell centre in the body.
class CoverageGrid {
 public:
  CoverageGrid(double s, double a, int cells_per_a, bool chamber)
      : chamber_(chamber),
        delta_(a / cells_per_a),
        n_(chamber ? cells_per_a : 2 * cells_per_a),
        origin_(chamber ? 0.0 : -a),
        state_(std::size_t(n_) * n_ * n_, 0) {
    const double cell = delta_ * delta_ * delta_;
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        for (int k = 0; k < n_; ++k) {
          if (chamber_ && (j > i || k > j)) continue;
          if (superball_implicit(point(i, j, k), s, a) > 1.0) continue;
          state_[index(i, j, k)] = 1;
          double w = cell;
          if (chamber_) w /= (i == j && j == k) ? 6.0 : (i == j || j == k) ? 2.0 : 1.0;
          total_ += w;
        }
      }
    }
  }

  /// Weight of the still uncovered sample points inside the ball (mark = false), or mark them.
  double visit(const Vec3& c, double r, bool mark) {
    const double cell = delta_ * delta_ * delta_;
    auto range = [&](double x, int& lo, int& hi) {
      lo = std::max(0, int(std::floor((x - r - origin_) / delta_)));
      hi = std::min(n_ - 1, int(std::ceil((x + r - origin_) / delta_)));
    };
    int i0, i1, j0, j1, k0, k1;
    range(c.x(), i0, i1);
    range(c.y(), j0, j1);
    range(c.z(), k0, k1);
    double sum = 0.0;
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= (chamber_ ? std::min(j1, i) : j1); ++j) {
        for (int k = k0; k <= (chamber_ ? std::min(k1, j) : k1); ++k) {
          char& st = state_[index(i, j, k)];
          if (st != 1 || (point(i, j, k) - c).squaredNorm() > r * r) continue;
          double w = cell;
          if (chamber_) w /= (i == j && j == k) ? 6.0 : (i == j || j == k) ? 2.0 : 1.0;
          sum += w;
          if (mark) st = 2;
        }
      }
    }
    if (mark) covered_ += sum;
    return sum;
  }

  void reset() {
    for (char& st : state_) st = st == 2 ? 1 : st;
    covered_ = 0.0;
  }
  double covered_fraction() const { return covered_ / total_; }

 private:
  Vec3 point(int i, int j, int k) const {
    return {origin_ + (i + 0.5) * delta_, origin_ + (j + 0.5) * delta_,
            origin_ + (k + 0.5) * delta_};
  }
  std::size_t index(int i, int j, int k) const { return (std::size_t(i) * n_ + j) * n_ + k; }

  bool chamber_;
  double delta_;
  int n_;
  double origin_;
  std::vector<char> state_;  ///< 0 outside, 1 uncovered, 2 covered
  double total_ = 0.0, covered_ = 0.0;
};

/// The symmetric build: greedy over orbits, compass polish, prune.
class SymmetricBuilder {
 public:
  explicit SymmetricBuilder(const ClumpOptions& o)
      : o_(o), volume_(superball_volume(o.s, o.a)), grid_(o.s, o.a, 40, true) {
    make_candidates(24);
  }

  BuiltClump build() {
    if (o_.target_fill > 0.0) {
      while (fill_ < o_.target_fill + fill_margin) {
        if (!add_best(1 << 30)) break;
        polish(0.02 * o_.a, 1e-3 * o_.a);
      }
      polish(4e-3 * o_.a, 2e-6 * o_.a);
      prune();
      reduce();
    } else {
      while (add_best(o_.max_spheres - count())) polish(0.02 * o_.a, 1e-3 * o_.a);
      polish(4e-3 * o_.a, 2e-6 * o_.a);
    }
    SphereList generators;
    for (const Orbit& orbit : orbits_) generators.push_back({orbit.centre, orbit.radius});
    return {expand_orbits(generators), fill_};
  }

 private:
  static constexpr double fill_margin = 1e-8;  ///< far above the union's ~1e-12 error

  void make_candidates(int per_a) {
    const double h = o_.a / per_a;
    auto add = [&](OrbitType t, double u, double v, double w) {
      const Orbit orbit = make_orbit(t, {u, v, w}, o_.s, o_.a);
      if (orbit.radius > 0.02 * o_.a) candidates_.push_back(orbit);
    };
    add(OrbitType::origin, 0, 0, 0);
    for (int i = 1; i <= per_a; ++i) {
      add(OrbitType::axis, i * h, 0, 0);
      add(OrbitType::face_diagonal, i * h, 0, 0);
      add(OrbitType::body_diagonal, i * h, 0, 0);
      for (int j = 1; j < i; ++j) {
        add(OrbitType::mirror_z0, i * h, j * h, 0);
        add(OrbitType::mirror_yz, i * h, j * h, 0);
        add(OrbitType::mirror_xy, i * h, j * h, 0);
        for (int k = 1; k < j; ++k) add(OrbitType::general, i * h, j * h, k * h);
      }
    }
  }

  int count() const {
    int n = 0;
    for (const Orbit& orbit : orbits_) n += orbit_size(orbit.type);
    return n;
  }

  /// Union fill; `quick` (7-point panels, ~1e-8) for the compass search's comparisons,
  /// else 15-point panels (~1e-13) for decisions against the target.
  double exact_fill(const std::vector<Orbit>& orbits, bool quick = false) const {
    SphereList generators;
    for (const Orbit& orbit : orbits) {
      if (orbit.radius > 0.0) generators.push_back({orbit.centre, orbit.radius});
    }
    UnionOptions fast;
    fast.adaptive = false;
    fast.moments = false;
    fast.gauss_only = quick;
    return symmetric_union_moments(generators, fast).volume / volume_;
  }

  /// Adds the candidate orbit of at most `room` spheres with the most new volume per sphere.
  bool add_best(int room) {
    grid_.reset();
    for (const Orbit& orbit : orbits_) grid_.visit(orbit.centre, orbit.radius, true);
    double best_value = 1e-6 * volume_;
    const Orbit* best = nullptr;
    for (const Orbit& c : candidates_) {
      const int m = orbit_size(c.type);
      if (m > room) continue;
      // Cheap bound first: an orbit adds at most one full sphere volume per sphere.
      if (4.0 / 3.0 * std::numbers::pi * std::pow(c.radius, 3) <= best_value) continue;
      const double value = 48.0 * grid_.visit(c.centre, c.radius, false) / m;
      if (value > best_value) {
        best_value = value;
        best = &c;
      }
    }
    if (best == nullptr) return false;
    orbits_.push_back(*best);
    fill_ = exact_fill(orbits_);
    return true;
  }

  /// Compass search over every generator's stratum coordinates; steps halve from `step` to
  /// `min_step`. Each trial moves one coordinate, so only that orbit's radius is recomputed.
  void polish(double step, double min_step) { fill_ = polish_orbits(orbits_, step, min_step); }

  double polish_orbits(std::vector<Orbit>& orbits, double step, double min_step) const {
    double best = exact_fill(orbits, true);
    while (step >= min_step) {
      bool improved = false;
      for (Orbit& orbit : orbits) {
        for (int p = 0; p < degrees_of_freedom(orbit.type); ++p) {
          for (const double sign : {1.0, -1.0}) {
            const Orbit saved = orbit;
            std::array<double, 3> params = orbit.params;
            params[p] += sign * step;
            orbit = make_orbit(orbit.type, params, o_.s, o_.a);
            const double trial = orbit.radius > 0.0 ? exact_fill(orbits, true) : -1.0;
            if (trial > best + 1e-13) {
              best = trial;
              improved = true;
              break;
            }
            orbit = saved;
          }
        }
      }
      if (!improved) step *= 0.5;
    }
    return exact_fill(orbits);
  }

  /// Removes orbits (largest first, later ones first among equals) while, after re-polishing,
  /// the target fill still holds.
  void prune() {
    bool removed = true;
    while (removed && orbits_.size() > 1) {
      removed = false;
      std::vector<std::size_t> order(orbits_.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = order.size() - 1 - i;
      std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return orbit_size(orbits_[x].type) > orbit_size(orbits_[y].type);
      });
      for (const std::size_t i : order) {
        std::vector<Orbit> trial = orbits_;
        trial.erase(trial.begin() + i);
        const double f = trial_fill(trial);
        if (f >= o_.target_fill + fill_margin) {
          orbits_ = trial;
          fill_ = f;
          removed = true;
          break;
        }
      }
    }
  }

  /// Coarse polish first; the fine one only when the target is within reach.
  double trial_fill(std::vector<Orbit>& orbits) const {
    const double coarse = polish_orbits(orbits, 0.02 * o_.a, 4e-3 * o_.a);
    if (coarse < o_.target_fill - 1.5e-3) return coarse;
    return polish_orbits(orbits, 4e-3 * o_.a, 2e-6 * o_.a);
  }

  /// The best candidate of one type for the given orbits, by new volume, or false.
  bool add_best_of_type(std::vector<Orbit>& orbits, OrbitType type) {
    grid_.reset();
    for (const Orbit& orbit : orbits) {
      if (type == OrbitType::origin && orbit.type == OrbitType::origin) return false;
      grid_.visit(orbit.centre, orbit.radius, true);
    }
    double best_gain = 0.0;
    const Orbit* best = nullptr;
    for (const Orbit& c : candidates_) {
      if (c.type != type) continue;
      const double gain = grid_.visit(c.centre, c.radius, false);
      if (gain > best_gain) {
        best_gain = gain;
        best = &c;
      }
    }
    if (best == nullptr) return false;
    orbits.push_back(*best);
    return true;
  }

  /// Structure moves that lower the count while the target still holds: replace one orbit by
  /// none, one or two orbits of fewer spheres in all (new ones placed greedily, then everything
  /// re-polished). Moves are tried lowest resulting count first; the first that holds the target
  /// is kept and the search restarts from it, until no move succeeds or the budget is spent.
  void reduce() {
    static constexpr std::array<OrbitType, 8> types{
        OrbitType::origin,        OrbitType::axis,      OrbitType::body_diagonal,
        OrbitType::face_diagonal, OrbitType::mirror_z0, OrbitType::mirror_yz,
        OrbitType::mirror_xy,     OrbitType::general};
    // Replacement sets, the largest totals first (most likely to hold the target).
    std::vector<std::vector<OrbitType>> sets{{}};
    for (std::size_t i = 0; i < types.size(); ++i) {
      sets.push_back({types[i]});
      for (std::size_t j = i; j < types.size(); ++j) sets.push_back({types[i], types[j]});
    }
    auto total = [](const std::vector<OrbitType>& set) {
      int n = 0;
      for (const OrbitType t : set) n += orbit_size(t);
      return n;
    };
    std::stable_sort(sets.begin(), sets.end(),
                     [&](const auto& x, const auto& y) { return total(x) > total(y); });
    bool reduced = true;
    while (reduced && trials_ < max_trials) {
      reduced = false;
      // Every move, the lowest resulting count first; the first that holds the target wins.
      struct Move {
        std::size_t orbit;
        const std::vector<OrbitType>* set;
        int count;
      };
      std::vector<Move> moves;
      const int n = count();
      for (std::size_t i = orbits_.size(); i-- > 0;) {
        const int removed = orbit_size(orbits_[i].type);
        for (const auto& set : sets) {
          if (total(set) < removed) moves.push_back({i, &set, n - removed + total(set)});
        }
      }
      std::stable_sort(moves.begin(), moves.end(),
                       [](const Move& x, const Move& y) { return x.count < y.count; });
      for (const Move& move : moves) {
        if (trials_ >= max_trials) break;
        std::vector<Orbit> trial = orbits_;
        trial.erase(trial.begin() + move.orbit);
        bool placed = true;
        for (const OrbitType t : *move.set) placed = placed && add_best_of_type(trial, t);
        if (!placed) continue;
        ++trials_;
        const double f = trial_fill(trial);
        if (f >= o_.target_fill + fill_margin) {
          orbits_ = trial;
          fill_ = f;
          reduced = true;
          break;
        }
      }
    }
  }

  static constexpr int max_trials = 400;  ///< a deterministic work budget for reduce()
  int trials_ = 0;

  const ClumpOptions& o_;
  double volume_;
  CoverageGrid grid_;
  std::vector<Orbit> candidates_;
  std::vector<Orbit> orbits_;
  double fill_ = 0.0;
};

/// Lazy greedy over single spheres (coverage is submodular, so stale gains are upper bounds).
BuiltClump build_unsymmetric(const ClumpOptions& o) {
  const double volume = superball_volume(o.s, o.a);
  CoverageGrid grid(o.s, o.a, 32, false);
  // Off-centre variant: no sphere may be larger than the first, else one central sphere would
  // swallow the body (s = 2) and the variant would not differ from the plain clump.
  const Vec3 first = o.offset * o.a;
  const double cap = o.variant == ClumpVariant::offcentre ? safe_radius(first, o.s, o.a) : 1e300;
  std::vector<Sphere> candidates;
  const int per_a = 16;
  for (int i = -per_a; i <= per_a; ++i) {
    for (int j = -per_a; j <= per_a; ++j) {
      for (int k = -per_a; k <= per_a; ++k) {
        const Vec3 c = Vec3(i, j, k) * (o.a / per_a);
        const double r = std::min(cap, safe_radius(c, o.s, o.a));
        if (r > 0.02 * o.a) candidates.push_back({c, r});
      }
    }
  }
  SphereList spheres;
  auto add = [&](const Sphere& sphere) {
    spheres.push_back(sphere);
    grid.visit(sphere.centre, sphere.radius, true);
  };
  if (o.variant == ClumpVariant::offcentre) {
    add({first, cap});
  }
  using Entry = std::pair<double, int>;  // (gain bound, -index): ties go to the lower index
  std::priority_queue<Entry> queue;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    // The sphere's own volume bounds its gain; exact gains are computed only when popped.
    queue.push({4.0 / 3.0 * std::numbers::pi * std::pow(candidates[i].radius, 3), -int(i)});
  }
  double fill = 0.0;
  auto done = [&]() {
    if (o.max_spheres > 0) return int(spheres.size()) >= o.max_spheres;
    if (grid.covered_fraction() < o.target_fill) return false;
    fill = union_volume(spheres) / volume;
    return fill >= o.target_fill + 1e-8;
  };
  while (!done() && !queue.empty()) {
    const auto [bound, neg_index] = queue.top();
    queue.pop();
    const Sphere& c = candidates[-neg_index];
    const double gain = grid.visit(c.centre, c.radius, false);
    if (gain <= 1e-9 * volume) continue;
    if (queue.empty() || gain >= queue.top().first) {
      add(c);
    } else {
      queue.push({gain, neg_index});
    }
  }
  return {spheres, union_volume(spheres) / volume};
}

}  // namespace

void validate(const ClumpOptions& o) {
  if (!(o.s >= 2.0) || !std::isfinite(o.s))
    throw Error("--s", "the exponent s must be finite and >= 2");
  if (!(o.a > 0.0) || !std::isfinite(o.a)) throw Error("--size", "the half-width a must be > 0");
  const bool by_fill = o.target_fill != 0.0, by_count = o.max_spheres != 0;
  if (by_fill == by_count) throw Error("--fill", "give exactly one of --fill and --spheres");
  if (by_fill && !(o.target_fill > 0.0 && o.target_fill <= 1.0)) {
    throw Error("--fill", "the target fill must lie in (0, 1]");
  }
  if (by_count && o.max_spheres < 1) throw Error("--spheres", "the sphere count must be >= 1");
  if (o.variant == ClumpVariant::offcentre &&
      superball_inscribed_radius(o.offset * o.a, o.s, o.a) < 0.05 * o.a) {
    throw Error("--offset", "the first sphere's centre must lie well inside the superball");
  }
  if (by_fill && o.target_fill > 0.999 && o.s != 2.0) {
    throw Error("--fill", "fills above 0.999 need thousands of spheres; not supported");
  }
}

BuiltClump build_clump(const ClumpOptions& options) {
  validate(options);
  if (options.symmetric && options.variant == ClumpVariant::centred) {
    return SymmetricBuilder(options).build();
  }
  return build_unsymmetric(options);
}

}  // namespace superdem
