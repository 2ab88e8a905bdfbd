#pragma once
/// Step 6 of the loop: forces and torques on every body from the contact law summed over the
/// touching sphere pairs of different bodies, and over sphere-wall contacts.
///
/// Guarantees: Newton's third law holds pair by pair (the force on j is exactly minus the
/// force on i); with LeverArm::contact_point both bodies see the force at the same point, so
/// the total angular momentum of a non-periodic system is conserved to rounding. Forces are
/// summed in the list's key order, so they do not depend on when the list was rebuilt.
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include "contact/contact_law.hpp"
#include "neighbor/contact_list.hpp"
#include "neighbor/sphere_frames.hpp"
#include "state/system_state.hpp"

namespace superdem {

/// Tangential springs of sphere-wall contacts, keyed by (body id, sphere, wall).
struct WallContacts {
  struct Entry {
    Vec3 spring = Vec3::Zero();
    std::int64_t last_touch = -1;
  };
  std::map<std::tuple<std::int64_t, std::int32_t, std::int32_t>, Entry> entries;
};

/// Contacts evaluated together by the force pass (one AVX-512 vector of doubles).
inline constexpr int lanes = 8;
/// Blocks of `lanes` contacts whose law the force pass evaluates together (compute_forces).
inline constexpr int law_group = 4;

/// One block of `lanes` touching sphere pairs, a structure of arrays: the contact law's inputs
/// gathered from the bodies, spheres and springs, and its outputs (force_pass.cpp).
struct alignas(64) LawBlock {
  // In: minimum-image X_i - X_j; sphere a's offset from X_i and radius, b's from X_j; the
  // relative centre-of-mass velocity v_i - (v_j + image velocity); both angular velocities;
  // m_eff; the spring (zeroed when the pair did not touch at the previous evaluation).
  alignas(64) double branch_x[lanes], branch_y[lanes], branch_z[lanes];
  alignas(64) double a_x[lanes], a_y[lanes], a_z[lanes], a_r[lanes];
  alignas(64) double b_x[lanes], b_y[lanes], b_z[lanes], b_r[lanes];
  alignas(64) double v_x[lanes], v_y[lanes], v_z[lanes];
  alignas(64) double wi_x[lanes], wi_y[lanes], wi_z[lanes], wj_x[lanes], wj_y[lanes], wj_z[lanes];
  alignas(64) double m_eff[lanes];
  alignas(64) double s_x[lanes], s_y[lanes], s_z[lanes];  // in and out: the spring
  // Out: force on i, torques on i and (to subtract) on j, unit normal, lever of i, overlap,
  // signed normal force.
  alignas(64) double f_x[lanes], f_y[lanes], f_z[lanes];
  alignas(64) double ti_x[lanes], ti_y[lanes], ti_z[lanes], tj_x[lanes], tj_y[lanes], tj_z[lanes];
  alignas(64) double n_x[lanes], n_y[lanes], n_z[lanes], li_x[lanes], li_y[lanes], li_z[lanes];
  alignas(64) double overlap[lanes], normal_force[lanes];
};

/// Buffers of the force pass, kept between steps so the hot loop allocates nothing.
struct ForceScratch {
  std::vector<Vec3> branch;             ///< per body pair: minimum-image X_i - X_j
  std::vector<Vec3> image_velocity;     ///< per body pair: velocity of j's image (x only, sheared box)
  /// The candidates that touch now (a prefix, padded as touch_* when compacted; the buffer only grows).
  std::vector<std::int32_t> touching;
  /// Set by find_touching's row scan (one centred sphere per body, one shape, AVX-512VL): then
  /// `branch` and `image_velocity` are not written, and the touching candidates' own values are
  /// here instead, in touching order (entry k is candidate touching[k]): the branch vector's
  /// x, y, z, the image velocity's x (sheared box), the body slots i, j, and whether the spring
  /// carries on (1: the pair touched at the previous evaluation; 0: it restarts from zero; the
  /// scan then marks the pair's last_touch, which it reads as whole vectors in list order, where
  /// the force pass would read it one lane at a time); each padded with `lanes` copies of the
  /// last entry, so that the force pass reads whole vectors.
  bool compacted = false;
  std::vector<double> touch_x, touch_y, touch_z, touch_jump;
  std::vector<std::int32_t> touch_i, touch_j, touch_keep;
  /// A step's force and torque sums when there are as many contacts as bodies or more
  /// (compute_forces' RowSums): four doubles a body from a 64-byte boundary, forces then
  /// torques; whole-row loads and stores, which the next load of the same row takes from the
  /// store (a masked store of three doubles it waits for).
  std::vector<double> row_sums;
  LawBlock group[law_group];            ///< the contact law's lanes, law_group blocks at a time
  /// For the force pass's choice of law (compute_forces): the blocks of the last pass that
  /// tried leaving the cap out and how many of them slid (reset to none slid, so that the next
  /// pass tries again, after 256 passes that did not try), and the passes since one tried.
  std::size_t blocks = 0, sliding_blocks = 0, passes_since_try = 0;
};

/// What the observer needs from a force evaluation (filled only when asked: it costs a little).
struct ContactTotals {
  std::int64_t sphere_contacts = 0;  ///< touching sphere-sphere pairs
  std::int64_t body_contacts = 0;    ///< body pairs with at least one touching sphere pair
  std::int64_t wall_contacts = 0;    ///< touching sphere-wall pairs
  double elastic_energy = 0.0;       ///< sum of kn delta^2 / 2 + kt |xi|^2 / 2
  Mat3 virial = Mat3::Zero();        ///< sum over body-body contacts of branch (X_i - X_j) (x) F_ij
  std::vector<Vec3> wall_force;      ///< total force the grains exert on each wall
};

/// One touching sphere pair (or sphere-wall contact), for measurements.
struct ContactRecord {
  int body_i = 0;          ///< body slot
  int body_j = 0;          ///< body slot, or -1 - w for wall w
  int sphere_i = 0, sphere_j = 0;  ///< sphere indices in their shapes (sphere_j = -1 for a wall)
  Vec3 normal = Vec3::Zero();             ///< unit, from j to i
  double overlap = 0.0;    ///< in a
  double normal_force = 0.0;  ///< signed normal component on i (kn delta - damping)
  Vec3 force = Vec3::Zero();              ///< total force on i
  Vec3 branch = Vec3::Zero();             ///< X_i - X_j (minimum image); zero for a wall
  Vec3 lever_i = Vec3::Zero();            ///< from X_i to where the force acts
};

/// Which bodies may hold a nonzero force or torque (slots, each once), when few do: a gas's
/// pass then zeroes only last pass's bodies, and the kicks visit only these (Simulation). A
/// body outside holds exactly +0 force and torque, so skipping it changes no bit of a kick
/// (v + h (+0) / m is v, save that it would turn a velocity component of -0 into +0).
struct ForcedBodies {
  bool all = true;                  ///< unknown, or too many to list: every body
  std::vector<std::int32_t> slots;  ///< when !all
  std::vector<unsigned char> mark;  ///< scratch, one per body (all zero between passes)
  /// The slots for kick(): null when every body is to be visited.
  const std::vector<std::int32_t>* listed() const { return all ? nullptr : &slots; }
};

struct ForcePassOptions {
  bool update_springs = true;
  bool observe = false;
  std::vector<ContactRecord>* records = nullptr;  ///< filled with every touching contact when set
  /// Per body slot, whether this pass owns the body (the parallel engine; null: every body).
  /// Wall contacts are evaluated for owned bodies only; a sphere pair is counted in the totals
  /// and records only when body i (the smaller id) is owned, so that summing the totals of all
  /// ranks counts every contact once. Forces on bodies that are not owned are not meaningful.
  const std::vector<char>* owned = nullptr;
  /// In: the bodies whose force or torque may be nonzero now (null or all: every body); out:
  /// those after this pass, listed when they are fewer than an eighth of the bodies.
  ForcedBodies* forced = nullptr;
};

/// The first pass of compute_forces, alone (also timed by the kernel benchmark): the list's
/// body pairs' minimum-image branch vectors (and image velocities) into scratch.branch, or the
/// touching ones' into scratch.touch_* (ForceScratch::compacted), and the candidates whose
/// spheres overlap now, in list order, into a prefix of scratch.touching. Returns how many
/// overlap. When compacted it also marks the touching candidates' last_touch with `evaluation`
/// (compute_forces does it otherwise).
std::size_t find_touching(const SystemState& state, const SphereFrames& frames, ContactList& list,
                          std::int64_t evaluation, ForceScratch& scratch);

/// Zeroes the bodies' forces and torques and accumulates all contact forces. `evaluation` tags
/// this force evaluation (the step whose positions are used); a spring continues only when its
/// pair also touched at evaluation - 1. `update_springs` is false only for the set-up
/// evaluation of a fresh start (as LAMMPS' setup), where springs must not advance.
ContactTotals compute_forces(SystemState& state, const SphereFrames& frames, ContactList& list,
                             WallContacts& wall_contacts, const ContactParameters& params, double dt,
                             std::int64_t evaluation, ForcePassOptions options, ForceScratch& scratch);

}  // namespace superdem
