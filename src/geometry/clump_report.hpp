#pragma once
/// Measures a clump against its ideal superball. Guarantees: the fill is the union volume (never
/// a sum of sphere volumes) with its error estimate; containment is judged against the exact
/// inscribed radius at each centre; the buried-sphere rule is the engine's (shape.hpp:
/// exposed_spheres with burial_margin); the surface error samples the superball surface with an
/// area-weighted rule. Everything is deterministic.
#include <vector>

#include "geometry/sphere.hpp"
#include "geometry/union_volume.hpp"
#include "math/vec.hpp"

namespace superdem {

/// A sphere reaching outside the superball.
struct Protrusion {
  int index;      ///< into the clump's sphere list
  double excess;  ///< radius minus the inscribed radius at its centre, in a
};

struct ClumpReport {
  double s = 0.0, a = 1.0;
  int n_spheres = 0;
  bool symmetric = false;     ///< invariant under the 48 cube operations (to 1e-12 a)
  double ideal_volume = 0.0;  ///< V(s) = the body mass at density 1, in a^3
  double ideal_moment = 0.0;  ///< principal moment of the ideal superball, in a^5
  UnionMoments union_props;   ///< of the union of the spheres
  double fill = 0.0;          ///< union volume / V(s)
  double fill_error = 0.0;    ///< estimated absolute error of fill
  /// Distance from the superball surface to the clump's union, area-weighted over the surface.
  double surface_rms = 0.0, surface_max = 0.0;  ///< in a
  int surface_samples = 0;
  std::vector<int> exposed;  ///< spheres that can touch another body
  int n_buried = 0;
  double r_min = 0.0, r_max = 0.0;  ///< in a
  std::vector<Protrusion> outside;  ///< spheres not inside the superball
};

/// Spheres whose radius exceeds the inscribed radius at their centre by more than `tolerance`.
std::vector<Protrusion> spheres_outside(const SphereList& spheres, double s, double a,
                                        double tolerance = 1e-12);

/// The full report. `surface_resolution` is the number of chart cells per edge on each of the
/// 48 surface patches (about resolution²/2 samples per patch).
ClumpReport analyse_clump(const SphereList& spheres, double s, double a,
                          int surface_resolution = 120);

}  // namespace superdem
