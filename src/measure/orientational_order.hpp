#pragma once
/// Cubatic orientational order of cube-like bodies, from the body axes e_a = R(q) e_x, e_y, e_z.
///
/// Definition: the fourth-rank orientation tensor of each body, T_i = Σ_a e_a⊗e_a⊗e_a⊗e_a, is
/// invariant under the 24 rotations of the cube (they permute the axes up to sign), so it sees
/// a cube's orientation and nothing else. Its isotropic average is
/// T_iso = (δδ + δδ + δδ)/5 (Σ over the three pairings), and with T̄ = (1/N) Σ_i T_i:
///   S4 = |T̄ - T_iso| / |T_aligned - T_iso| = sqrt((|T̄|² - 9/5) / (6/5)),
/// |·| the Frobenius norm over the 81 components (|T_i|² = 3, <T_i, T_iso> = |T_iso|² = 9/5).
/// The pair form, S4² = (1/N²) Σ_ij (Σ_ab (e_ia·e_jb)^4 - 9/5) / (6/5), is the pair-averaged
/// fourth-rank alignment of the bodies' axes, so S4 needs no director and no lab frame.
///
/// Guarantees:
///  - S4 = 1 exactly (to rounding) when all bodies share an orientation up to the cube's
///    symmetries, whatever that common orientation is;
///  - S4 is invariant under a common rotation of all bodies (the lab frame), by construction;
///  - for N independent uniformly random orientations E[S4²] = 1/N (the self terms), so
///    S4 ≈ 1/√N; `s4_squared_unbiased` drops the self terms, (N S4² - 1)/(N - 1), and has
///    zero mean for random orientations (it can be slightly negative);
///  - for bodies scattered about a common frame R0 by rotations whose distribution has the
///    cube's symmetry (e.g. isotropic), S4 = |P4|, with P4 the cubatic order parameter of
///    Veerman & Frenkel (Phys. Rev. A 45, 5632 (1992); used for polyhedra by Agarwal &
///    Escobedo, Nature Materials 10, 230 (2011)),
///    P4 = (1/14N) Σ_i Σ_a (35 (e_ia·n)^4 - 30 (e_ia·n)^2 + 3), evaluated with n an axis of R0:
///    both are (5 <Σ_a (e_a·n)^4> - 3)/2 up to sign, linear in the scatter's fourth moment.
///    S4 needs no maximisation over n, and, being a norm, is never negative: a scatter that
///    puts the axes preferentially between R0's axes (P4 < 0) is order too.
#include <cstdint>
#include <nlohmann/json.hpp>

#include "state/system_state.hpp"

namespace superdem {

struct CubaticOrder {
  double s4 = 0.0;                   ///< |T̄ - T_iso| / |T_aligned - T_iso|, in [0, 1]
  double s4_squared_unbiased = 0.0;  ///< (N S4² - 1)/(N - 1): the pair average without self pairs
  std::int64_t bodies = 0;
};

CubaticOrder cubatic_order(const SystemState& state);

void to_json(nlohmann::json& j, const CubaticOrder& c);

}  // namespace superdem
