#!/usr/bin/env python3
"""Writes the shear fixtures of tests/unit/test_analysis_fig4.cpp and test_analysis_fig5.cpp.

Run from this folder: `python3 make_fixtures.py` (rewrites shear_campaign/ and its sibling
fixture folders shear_malformed/, shear_two_shapes/, shear_too_few/).

Every result.json has the structure superdem run writes for a shear case (src/cli/run_command.cpp
and ShearProtocol::result in src/protocols/shear.cpp: every key, with short sample arrays and a
short profile), but its measured values are chosen by hand, on exact rheology laws, so that the
fits have known answers (PHYSICS.md section 6: mu~ = mu~0 + d I^alpha):

  s = 2 (spheres 1 and 1.4), mu = 0:   mu~ = 0.1 + 0.5 I^0.5 at I = 1e-4 * 4^k, k = 0..5
                                       (mu~ = 0.105, 0.11, 0.12, 0.14, 0.18, 0.26), error 0.002
  s = 2, mu = 0.5:                     mu~ = 0.3 + 0.8 I at I = 1e-4, 1e-3, 1e-2, 0.05, 0.1
                                       (0.30008, 0.3008, 0.308, 0.34, 0.38), error 0.004;
                                       the last case's steady state was not detected
  s = 3 (clumps), mu = 0:              3 points only (too few for the no-curvature rule)
  s = 6 (clumps), mu = 0:              mu~ = 0.2 + 1.0 I^0.5 (d = 5 mu~0), same I as s = 2,
                                       (0.21, 0.22, 0.24, 0.28, 0.36, 0.52), error 0.003

so that mu~/mu~0 - 1 = 5 I^0.5 for both frictionless shapes (the collapse). The bulk slab's
mu~ is the wall's plus 0.001 (the reader must take /shear/mu, the wall's). The nominal shear
rate is 1.05 times the bulk one, so the nominal I is 1.05 I: fitted against it, d becomes
d / 1.05^alpha with mu~0 and alpha unchanged. Pxx = 1e-3 kn/a, kn = 2e5, gap 22 a:
I = 2 gammadot sqrt(rho / (Pxx kn)), so gammadot = I sqrt(200) / 2.
The campaign also lists a packing case (a copy of ../campaign/s2_low_mu0_seed1, which the flow
figures set aside) and an unfinished case (a log, no result.json).
"""
import json
import math
import os
import shutil

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
KN = 2e5
PXX = 1e-3
GAP = 22.0
NOMINAL_OVER_BULK = 1.05


def me(mean, error):
    return {"mean": mean, "error": error}


def shapes_for(s):
    if s == 2:
        return [{"name": "small", "sphere": 1.0}, {"name": "large", "sphere": 1.4}]
    return [
        {"name": "small", "file": f"clumps/s{s:g}_f0.95.txt", "size": 1.0, "mass": "ideal", "s": float(s)},
        {"name": "large", "file": f"clumps/s{s:g}_f0.95.txt", "size": 1.4, "mass": "ideal", "s": float(s)},
    ]


def resolved_case(name, s, mu, v_upp, seed, shapes=None):
    settings = shear_settings(v_upp)
    protocol = dict(settings)
    return {
        "name": name,
        "shapes": shapes if shapes is not None else shapes_for(s),
        "bodies": [{"shape": "small", "count": 137}, {"shape": "large", "count": 50}],
        "box": {"size": [60.0, 12.0, 7.0], "x": "walls"},
        "contact": {"kn": KN, "kt": KN / 2, "gamma_n": 33.5, "gamma_t": 16.75, "mu": mu,
                    "lever_arm": "contact_point"},
        "contact_time": 0.010181297054231696,
        "dt": 0.00020362594108463392,
        "initial": {"speed": 0.0, "spin": 0.0},
        "log_interval": 20000,
        "protocol": protocol,
        "rotation": "no_squish",
        "seed": seed,
        "skin": 0.02,
        "checkpoint": {"every_minutes": 30.0, "every_steps": 0, "keep": 2},
        "snapshots": {"contacts": False, "every_steps": 0},
    }


def shear_settings(v_upp):
    return {"type": "shear", "pressure": PXX, "v_upp": v_upp, "wall_layer": 1.5, "gamma_factor": 44.0,
            "fill_gamma_factor": 11.0, "fill_tolerance": 0.05, "fill_hold_time": 2.0, "window_strain": 1.0,
            "min_transient_strain": 1.0, "max_transient_strain": 6.0, "average_strain": 2.0, "blocks": 8,
            "measure_every": 50, "profile_every": 4, "bin_width": 1.0, "bulk_margin": 2.0, "max_time": 1e5}


def shear_result(inertial_number, mu_tilde, mu_error, steady=True):
    """ShearProtocol::result's structure with the given I (bulk) and mu~ (upper wall)."""
    target = PXX * KN
    rate = inertial_number * math.sqrt(target) / 2.0          # the bulk shear rate, 1/tau
    nominal_rate = NOMINAL_OVER_BULK * rate
    v_upp = nominal_rate * GAP
    tau = mu_tilde * target
    i_error = 0.02 * inertial_number
    bins = []
    for k in range(22):
        x = k + 0.5
        bins.append({"x": x, "count": 8.5, "v_y": rate * (x - GAP / 2) + v_upp / 2, "packing_fraction": 0.58})
    result = {
        "settings": shear_settings(v_upp),
        "servo": {"gamma": 40273.0, "fill_gamma": 10068.0,
                  "rule": "dx/dt = (P - Pxx) A / Gamma, Gamma = gamma_factor m / sqrt(m / kn), m the lightest "
                          "shape's mass"},
        "rough_walls": {"frozen_lower": 14, "frozen_upper": 15,
                        "rule": "bodies whose centre lies within wall_layer of a flat wall at the end of the fill, "
                                "moved rigidly with it"},
        "steady_state": {"detected": steady, "strain_at_start_of_average": 3.0 if steady else 6.0,
                         "time_shear_began": 120.0, "time_average_began": 120.0 + 3.0 * GAP / v_upp,
                         "audit": {"strain": 3.0, "windows": [1.0, 2.0, 3.0],
                                   "mu": {"previous": me(mu_tilde, mu_error), "last": me(mu_tilde, mu_error),
                                          "tolerance": 2 * math.hypot(mu_error, mu_error), "agree": True},
                                   "gap": {"previous": me(GAP, 0.01), "last": me(GAP, 0.01), "tolerance": 0.028,
                                           "agree": steady},
                                   "rule": "the last two windows of window_strain agree in mean mu~ (upper wall) "
                                           "and mean gap within twice their combined block error (4 blocks each)"}},
        "samples": {"strain": [0.0, 0.5, 1.0], "gap": [GAP, GAP, GAP], "p_upper": [target] * 3,
                    "tau_upper": [tau] * 3, "p_lower": [target] * 3, "tau_lower": [tau] * 3,
                    "time": [120.0, 120.0 + 0.5 * GAP / v_upp, 120.0 + GAP / v_upp]},
        "wall_stress": {"p_upper": me(target, 0.5), "tau_upper": me(tau, mu_error * target),
                        "p_lower": me(target, 0.5), "tau_lower": me(tau, mu_error * target),
                        "mu_upper": me(mu_tilde, mu_error), "mu_lower": me(mu_tilde, mu_error),
                        "p_upper_kn_units": PXX,
                        "rule": "force of the grains on the frozen layer plus its flat wall, per area; tau is the y "
                                "component (upper: as exerted on the wall, lower: minus it, so both have the sign "
                                "of sigma_xy)"},
        "gap": me(GAP, 0.01),
        "profile": {"bins": bins, "bin_width": 1.0, "x_from": "the lower flat wall", "bulk_bins": [4, 18],
                    "rule": "mobile bodies by centre; v_y mass-weighted; packing fraction = ideal volume of the "
                            "bodies whose centre is in the bin / bin volume"},
        "bulk": {"sigma_xx": me(target, 1.0), "sigma_xy": me(tau, mu_error * target),
                 "sigma_yx": me(tau, mu_error * target), "mu": me(mu_tilde + 0.001, mu_error),
                 "kinetic_xx": me(0.01 * target, 0.0001 * target), "kinetic_xy": me(0.0, 0.0001 * target),
                 "packing_fraction": me(0.58, 0.002), "slab": [4.0, 18.0], "blocks_used": 8,
                 "rule": "contacts between mobile bodies with the branch midpoint in the slab, branch (x) force / "
                         "V, plus the kinetic part about each bin's mean velocity; sigma_xy = sum R_x F_y / V"},
        "shear_rate": {"bulk": me(rate, 0.02 * rate), "nominal": nominal_rate,
                       "rule": "bulk: least-squares slope of the bins' v_y over the bulk slab; nominal: v_upp / gap"},
        "inertial_number": {"bulk": me(inertial_number, i_error),
                            "nominal": NOMINAL_OVER_BULK * inertial_number},
        "mu": me(mu_tilde, mu_error),
        "first_layer": {"v_lower": 0.0, "v_upper": v_upp, "relative_lower": 0.0, "relative_upper": 0.0,
                        "bulk_rate_times_2a": 2 * rate,
                        "rule": "mass-weighted v_y of the mobile bodies whose centre is within 2 a beyond each "
                                "frozen layer, against the wall's velocity (0 and v_upp)"},
        "wall_slip": {"lower": 0.0, "upper": 0.0, "over_v_upp": [0.0, 0.0],
                      "rule": "wall velocity minus a mass-weighted line through the mobile bins within 4 a beyond "
                              "the frozen layer, extrapolated to its edge (wall_layer from the flat wall)"},
    }
    return result, v_upp


def v_upp_of(result):
    return result["shear"]["settings"]["v_upp"]


def run_result(case_id, s, mu, inertial_number, mu_tilde, mu_error, steady=True, shapes=None, seed=1):
    shear, v_upp = shear_result(inertial_number, mu_tilde, mu_error, steady)
    case = resolved_case(case_id, s, mu, v_upp, seed, shapes)
    return {
        "code_version": "fixture (written by tests/data/analysis/shear_campaign/make_fixtures.py)",
        "case": case,
        "case_digest": "fixture",
        "bodies": 187,
        "spheres": 187 if s == 2 else 187 * 69,
        "final": {"step": 1000000, "time": 203.6},
        "protocol": "shear",
        "final_checkpoint": "checkpoint_000001000000.h5",
        "performance": {"wall_seconds_last_segment": 1.0, "steps_last_segment": 1000000, "steps_total": 1000000,
                        "simulated_time": 203.6, "steps_per_second": 1e6, "sphere_steps_per_second": 1.87e8,
                        "list_builds": 1000, "candidate_pairs": 1000},
        "shear": shear,
    }


def write_campaign(folder, name, entries):
    """entries: (id, parameters, result or None (unfinished))."""
    path = os.path.join(ROOT, folder)
    for entry in os.listdir(path) if os.path.isdir(path) else []:
        full = os.path.join(path, entry)
        if os.path.isdir(full):
            shutil.rmtree(full)
        elif entry != "make_fixtures.py":
            os.remove(full)
    os.makedirs(path, exist_ok=True)
    index = {"format": "superdem-campaign-index", "campaign": name, "tier": "demo",
             "description": "hand-written shear results on exact rheology laws, for the analysis tests",
             "file": f"tests/data/analysis/{folder}/campaign.json", "code_version": "fixture",
             "cases": [{"id": i, "parameters": p} for i, p, _ in entries]}
    with open(os.path.join(path, "campaign.json"), "w") as f:
        json.dump(index, f, indent=1)
        f.write("\n")
    for case_id, _, result in entries:
        os.makedirs(os.path.join(path, case_id), exist_ok=True)
        if result is None:
            with open(os.path.join(path, case_id, "log.txt"), "w") as f:
                f.write("# step 0: phase fill\n")
            continue
        with open(os.path.join(path, case_id, "result.json"), "w") as f:
            if isinstance(result, str):
                f.write(result)
            else:
                json.dump(result, f, indent=1)
                f.write("\n")


def main():
    frictionless_i = [1e-4 * 4**k for k in range(6)]      # 1e-4 ... 0.1024, sqrt: 0.01 * 2^k
    mu_spheres0 = [0.105, 0.11, 0.12, 0.14, 0.18, 0.26]    # 0.1 + 0.5 sqrt(I)
    mu_cubes0 = [0.21, 0.22, 0.24, 0.28, 0.36, 0.52]       # 0.2 + 1.0 sqrt(I)
    frictional_i = [1e-4, 1e-3, 1e-2, 0.05, 0.1]
    mu_spheres05 = [0.30008, 0.3008, 0.308, 0.34, 0.38]    # 0.3 + 0.8 I
    entries = []
    for k, (i, m) in enumerate(zip(frictionless_i, mu_spheres0)):
        cid = f"s2_mu0_I{k}"
        r = run_result(cid, 2, 0.0, i, m, 0.002)
        entries.append((cid, {"mu": 0, "/protocol/v_upp": v_upp_of(r)}, r))
    for k, (i, m) in enumerate(zip(frictional_i, mu_spheres05)):
        cid = f"s2_mu0.5_I{k}"
        r = run_result(cid, 2, 0.5, i, m, 0.004, steady=(k != len(frictional_i) - 1))
        entries.append((cid, {"mu": 0.5, "/protocol/v_upp": v_upp_of(r)}, r))
    for k, (i, m) in enumerate(zip([1e-3, 1e-2, 1e-1], [0.16, 0.17, 0.2])):
        cid = f"s3_mu0_I{k}"
        r = run_result(cid, 3, 0.0, i, m, 0.003)
        entries.append((cid, {"s": 3, "mu": 0, "/protocol/v_upp": v_upp_of(r)}, r))
    for k, (i, m) in enumerate(zip(frictionless_i, mu_cubes0)):
        cid = f"s6_mu0_I{k}"
        r = run_result(cid, 6, 0.0, i, m, 0.003)
        entries.append((cid, {"s": 6, "mu": 0, "/protocol/v_upp": v_upp_of(r)}, r))
    entries.append(("s6_mu0_I6", {"s": 6, "mu": 0, "/protocol/v_upp": 2 * v_upp_of(r)}, None))
    # A packing: the packing fixture's first case (Figs. 2 and 3 can use it; 4 and 5 set it aside).
    with open(os.path.join(ROOT, "campaign", "s2_low_mu0_seed1", "result.json")) as f:
        packing = json.load(f)
    entries.append(("packing_s2_mu0", {"mu": 0}, packing))
    write_campaign("shear_campaign", "shear_fixture", entries)

    # A shear result that lost a key the figures need.
    broken = run_result("s2_mu0_I0", 2, 0.0, 1e-4, 0.105, 0.002)
    del broken["shear"]["inertial_number"]["bulk"]["mean"]
    write_campaign("shear_malformed", "shear_malformed", [("s2_mu0_I0", {"mu": 0}, broken)])

    # A case with two different shapes: not one point of one shape's rheology.
    mixed = [{"name": "small", "sphere": 1.0},
             {"name": "large", "file": "clumps/s6_f0.95.txt", "size": 1.4, "mass": "ideal", "s": 6.0}]
    write_campaign("shear_two_shapes", "shear_two_shapes",
                   [("mixed_mu0", {"mu": 0}, run_result("mixed_mu0", 2, 0.0, 1e-3, 0.12, 0.002, shapes=mixed))])

    # Shear cases, but no group with enough points for a fit: Fig. 4 draws them, Fig. 5 cannot.
    write_campaign("shear_too_few", "shear_too_few",
                   [(f"s2_mu0_I{k}", {"mu": 0}, run_result(f"s2_mu0_I{k}", 2, 0.0, i, m, 0.002))
                    for k, (i, m) in enumerate(zip(frictionless_i[:2], mu_spheres0[:2]))])


if __name__ == "__main__":
    main()
