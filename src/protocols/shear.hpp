#pragma once
/// Plane shear flow between two rough walls at a controlled normal stress (PHYSICS.md §5,
/// issue 7), the data of the mu(I) rheology. The cell is periodic in y and z and bounded in x by
/// the case's two flat walls (`"box": {"x": "walls"}`): wall 0 at the lower x face (fixed), wall 1
/// at the upper one (servo in x, velocity v_upp in y). The filling is the case's `bodies` groups
/// (the study: two sizes 1 : 1.4 in numbers 1.4^3 : 1). Pressures are P a / kn as in the packing
/// protocol; the grain density is 1 and a = 1.
///
/// Choices, with their reasons:
///  - Rough walls are layers of grains frozen to the flat walls: the bodies whose centre lies
///    within `wall_layer` of a flat wall *when the fill ends* (not at the dilute start: a dilute
///    layer would be a sparse, smooth-ish wall with holes down to the flat plane). From then on
///    a frozen body moves rigidly with its wall: before each step its velocity is set so that
///    the integrator's first half kick lands exactly on the wall's velocity and its angular
///    momentum so that it lands on zero (so the force evaluation sees the rigid pose), and after
///    the step velocity and angular momentum are overwritten again: the integrator's work on
///    them is discarded. The flat walls stay as a backstop (grains that find a hole in the layer).
///  - The force of the grains on a wall is the sum of the contact forces on its frozen bodies
///    (their `bodies.force` after the step) plus the flat wall's force (last_totals().wall_force).
///    Contacts of a frozen body with its own flat wall or with another body of its own layer are
///    internal to the wall and cancel in that sum (Newton's third law).
///  - The upper wall follows dx/dt = (P(t) - Pxx) A / Gamma with
///    Gamma = gamma_factor (m / tau) (A / gamma_area), m the mass of the lightest shape (the small
///    body), tau = sqrt(m / kn); gamma_factor = 44 as in the study, gamma_area = 700 a^2 the
///    study's wall (Ly Lz = 70 a x 10 a). Gamma scales with the wall's area so that the wall
///    answers a stress excess at the study's speed (dx/dt = (P - Pxx) gamma_area / (gamma_factor
///    m / tau)) whatever the cross-section: the servo's relaxation time Gamma / K, with the
///    packing's stiffness K proportional to A / gap, is then the study's at the study's gap. With
///    the study's Gamma unscaled, a cell of 1/6 of its area answers a dilation demand six times
///    more slowly, and a grain lock that spans a thin periodic cell (which cannot buckle
///    sideways) has to push the wall away at v_upp times its dilation angle with a force of
///    Gamma times that speed: about 5e4 (0.25 kn a) for s = 6 at v_upp = 2 in a 12 x 9 a cell,
///    sphere overlaps of a quarter of their radius (measured 2026-12-19; README, "The shear
///    protocol").
///    gamma_area = 0 turns the scaling off. P(t) is the force of the previous step (the servo is
///    explicit in time).
///    The same servo fills the cell: it starts from a dilute random placement and the upper wall
///    moves in at Pxx A / Gamma until the grains push back.
///  - The shear starts gently: v_y rises linearly from 0 to v_upp over ramp_time (ShearSettings).
///  - The fill ends when the mean P of every measurement interval has stayed within
///    `fill_tolerance` of Pxx for `fill_hold_time`.
///  - Steady state: the shear samples are cut into windows of `window_strain`; the flow is steady
///    when the last two complete windows agree in mean mu~ (upper wall) and in mean gap, each
///    within twice their combined block error (4 blocks per window), and the strain since the
///    shear began is at least `min_transient_strain`. When `max_transient_strain` passes without
///    that, averaging starts anyway and the result says `steady_detected: false`.
///  - Averaging over `average_strain` in `blocks` blocks; every error is the standard error of
///    the block means (blocks long compared with the stress correlation strain, a few tenths).
///  - mu~ of a wall is, per block, |<tau>| / <P> over the block's samples (the ratio of the mean
///    stresses, the study's |sigma_xy| / sigma_xx), then averaged over the blocks; not the mean of
///    the per-sample ratios, which is low when tau and P fluctuate together (3.8% for s = 6
///    clumps, P varying by 17%; figures/fidelity/README.md, "Estimator"). The steady-state test
///    uses the same estimator.
///  - Bulk stress: contacts between two mobile bodies whose branch midpoint lies in the bulk
///    slab (`bulk_margin` beyond both frozen layers), branch (x) force / V_slab, plus the kinetic
///    part sum m (v - <v>_bin)(v - <v>_bin) / V_slab of the mobile bodies whose centre lies in it.
///  - Profiles in x bins of `bin_width` from the lower flat wall, by body centre: mean v_y of the
///    mobile bodies, and the packing fraction as the ideal volume of the bodies whose centre is in
///    a bin over the bin's volume (centre binning: exact on average over a slab many bins wide,
///    it shows layering next to the walls).
///  - Wall slip: the wall's velocity minus the near-wall profile (a mass-weighted line through the
///    mobile bins within 4 a beyond the frozen layer) extrapolated to the layer's edge. Reported
///    beside it: the v_y of the first mobile layer (centres within 2 a beyond the frozen layer).
///    The near-wall line, not the bulk one: the shear rate is not uniform in a small cell (it
///    wanders over a few strains), and a bulk line extrapolated to the walls mixes that into a
///    "slip" that the profile next to the wall does not have.
///  - The bulk shear rate is the least-squares slope of the mobile bodies' v_y(x) over the bins
///    inside the bulk slab; the nominal one is v_upp / (wall-to-wall gap).
///    I = 2 gammadot a sqrt(rho / Pxx) with Pxx in force / area (Pxx kn).
///  - Under MPI (DistributedSimulation) every rank runs the protocol: the frozen layers are
///    chosen from the gathered global state, each rank moves the frozen bodies it owns (their
///    local slots are mapped again after every list rebuild, when bodies migrate), the wall
///    forces are summed per rank and then over ranks in rank order (one small collective per
///    step), and the profiles and bulk stress are measured on the gathered global state. Every
///    decision comes from these global values, so every rank takes the same ones. On one rank
///    the sums are the serial ones; between rank counts they differ by rounding, which the
///    servo (fed by the wall force) carries into the trajectory: runs on different rank counts
///    agree statistically, runs on the same count bit for bit.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/simulation.hpp"

namespace superdem {

class RunDriver;

struct ShearSettings {
  double pressure = 1e-3;          ///< Pxx a / kn
  double v_upp = 0.5;              ///< upper wall speed in y, a / tau_clock
  /// The wall's speed in y rises linearly from 0 to v_upp over this time after the fill (0: at
  /// once), and averaging never starts before it has: a wall set moving at v_upp in one step
  /// strikes the grains next to it at v_upp and sends a shear front through a packing held at
  /// only Pxx (near-cubes at v_upp = 2 reached sphere overlaps of 0.1 of their radius within a
  /// time of 2.5 after the start). 2 is many shear-wave crossings of these cells (about 0.1).
  double ramp_time = 2.0;
  double wall_layer = 1.5;         ///< frozen layer thickness (centre within this of a flat wall), a
  double gamma_factor = 44.0;      ///< Gamma = gamma_factor (m / tau) (A / gamma_area)
  double gamma_area = 700.0;       ///< a^2, the wall area at which Gamma = gamma_factor m / tau (0: no scaling)
  /// Gamma of the fill only, fill_gamma_factor m / tau, not scaled with the area (0: the shear's
  /// Gamma). The fill is preparation: a lighter servo closes a dilute gap faster (it moves in at
  /// Pxx A / Gamma); the shear always uses gamma_factor and gamma_area.
  double fill_gamma_factor = 0.0;
  /// Each frozen layer must cover at least this share of its wall (equal-volume discs over the
  /// area; the sphere cells' layers cover 0.44-0.78, the s = 6 cells' 0.45-0.87), or the run
  /// stops when the fill ends.
  double min_wall_coverage = 0.4;
  double fill_tolerance = 0.05;    ///< relative, on the mean P of a measurement interval
  double fill_hold_time = 2.0;     ///< P stays within the tolerance this long to end the fill
  double window_strain = 1.0;      ///< steady-state test window
  double min_transient_strain = 1.0;
  double max_transient_strain = 20.0;
  double average_strain = 2.0;     ///< averaging window after the steady state
  std::int64_t blocks = 8;         ///< blocks of the averaging window (error bars)
  std::int64_t measure_every = 50; ///< steps per sample (wall forces are averaged over every step)
  std::int64_t profile_every = 4;  ///< samples between profile and bulk-stress measurements
  double bin_width = 1.0;          ///< profile bins, a
  double bulk_margin = 2.0;        ///< bulk slab begins this far beyond each frozen layer, a
  double max_time = 1e5;           ///< an error after this simulated time
};

enum class ShearPhase { fill, shear, average, done };

class ShearProtocol {
 public:
  explicit ShearProtocol(ShearSettings settings) : settings_(settings) {}

  /// Advances the simulation by `measure_every` steps; true when done.
  bool advance(Engine& sim);

  ShearPhase phase() const { return phase_; }
  std::string phase_name() const;
  bool done() const { return phase_ == ShearPhase::done; }
  const ShearSettings& settings() const { return settings_; }
  double progress() const;

  nlohmann::json state_json() const;
  void restore(const nlohmann::json& state);
  /// Every measurement of the averaging window (see the header comment for the rules).
  nlohmann::json result(const Engine& sim) const;

  /// Gamma of the servo for this simulation (mass / time): gamma_factor (m / tau) (A / gamma_area).
  static double servo_gamma(const Engine& sim, double gamma_factor, double gamma_area);

 private:
  struct Accumulators;
  void check(const Engine& sim) const;
  void freeze(Engine& sim);
  void map_slots(const Engine& sim);
  void step_once(Engine& sim);
  void sample_profile(const Engine& sim);
  bool steady();
  double gap(const Engine& sim) const;

  ShearSettings settings_;
  ShearPhase phase_ = ShearPhase::fill;
  bool checked_ = false;
  double gamma_ = 0.0;                       ///< servo Gamma of the shear
  double fill_gamma_ = 0.0;                  ///< servo Gamma of the fill
  double pressure_now_ = 0.0;                ///< P on the upper wall after the last step, force/area
  double fill_in_tolerance_since_ = -1.0;    ///< time P entered the tolerance (-1: not in it)
  double strain_ = 0.0;                      ///< shear strain since the shear began (sum v_upp dt / gap)
  double average_started_strain_ = 0.0;
  double shear_started_time_ = 0.0;
  double average_started_time_ = 0.0;
  std::vector<std::int64_t> frozen_lower_, frozen_upper_;  ///< body ids (global, sorted)
  double coverage_lower_ = 0.0, coverage_upper_ = 0.0;     ///< the layers' layer_coverage()
  std::vector<int> slots_lower_, slots_upper_;             ///< the owned ones' local slots (derived)
  std::int64_t slots_built_at_ = -1;                       ///< the engine's list_builds() when mapped
  // Interval sums over the steps since the last sample.
  double sum_p_up_ = 0, sum_t_up_ = 0, sum_p_lo_ = 0, sum_t_lo_ = 0;
  std::int64_t interval_steps_ = 0;
  // Samples of the shear phases: strain, gap, P and shear stress on both walls.
  std::vector<double> s_strain_, s_gap_, s_p_up_, s_t_up_, s_p_lo_, s_t_lo_, s_time_;
  std::int64_t samples_in_average_ = 0;
  std::int64_t transient_samples_ = 0;       ///< samples before the averaging began
  bool steady_detected_ = false;
  nlohmann::json steady_audit_ = nlohmann::json::object();
  double bin_origin_ = 0.0;                  ///< lower flat wall x
  std::int64_t bins_ = 0;
  // Per block, per bin: count, sum m, sum m v (3), sum m v v (9), sum volume; and bulk stress sums.
  std::vector<std::vector<double>> profile_;  ///< [block][bin * 15 + k]
  std::vector<std::vector<double>> bulk_;     ///< [block]: 9 contact virial / V sums, sample count, slab volume sum
};

/// A block average: the mean of the block means and its standard error.
struct MeanError {
  double mean = 0.0, error = 0.0;
};

/// mu~ of a wall from its samples [first, last) cut into `blocks` equal runs: per block
/// |mean tau| / mean P, then the mean of the blocks and its standard error. Empty blocks (fewer
/// samples than blocks) give {0, 0}.
MeanError wall_friction(const std::vector<double>& tau, const std::vector<double>& p, std::size_t first,
                        std::size_t last, std::size_t blocks);

ShearSettings read_shear_settings(const nlohmann::json& object, const std::string& path);
nlohmann::json shear_settings_json(const ShearSettings& s);
/// The run driver of a `"type": "shear"` protocol (protocols/driver.cpp's make_driver).
std::unique_ptr<RunDriver> make_shear_driver(const nlohmann::json& settings);

}  // namespace superdem
