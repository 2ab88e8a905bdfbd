#pragma once
// Sphere packings made by the packing protocol, and the checks the packing tests share.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "protocols/driver.hpp"
#include "protocols/packing.hpp"

namespace superdem::packing_tests {

struct Packed {
  nlohmann::json result;
  Simulation sim;
};

/// Runs the packing protocol on a case (the case file's JSON) to the end and measures it.
inline Packed pack_case(const nlohmann::json& j) {
  const CaseConfig c = read_case(j, ".");
  Simulation sim(initial_state(c), c.settings);
  PackingProtocol protocol(read_packing_settings(c.protocol, "/protocol"));
  const auto start = std::chrono::steady_clock::now();
  while (!protocol.advance(sim)) {
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json r = measure_packing(sim);
  r["audit"] = protocol.audit_json();
  std::printf("[ packing ] %zu bodies, mu %g, seed %d: phi %.4f, z %.3f (all %.3f, rattlers %.3f), P %.3e, "
              "t %.1f, %lld steps, %lld probes, %.1f s\n",
              sim.state().bodies.size(), c.settings.contact.mu, j.value("seed", 1),
              r["packing_fraction"]["phi"].get<double>(), r["coordination"]["z_no_rattlers"].get<double>(),
              r["coordination"]["z_all"].get<double>(), r["coordination"]["rattler_fraction"].get<double>(),
              r["audit"]["contact_pressure"].get<double>(), sim.state().time, static_cast<long long>(sim.state().step),
              static_cast<long long>(protocol.probes()), seconds);
  return {r, std::move(sim)};
}

/// `protocol_overrides`: keys merged over {"type": "packing"} (e.g. {"drag_time": 1.0}).
inline Packed pack_spheres(int n, double mu, int seed, double start_phi,
                           const nlohmann::json& protocol_overrides = nlohmann::json::object()) {
  nlohmann::json protocol_keys = {{"type", "packing"}};
  protocol_keys.update(protocol_overrides);
  return pack_case({{"shapes", {{{"name", "ball"}, {"sphere", 1.0}}}},
                    {"bodies", {{{"shape", "ball"}, {"count", n}}}},
                    {"box", {{"packing_fraction", start_phi}}},
                    {"contact", {{"mu", mu}}},
                    {"seed", seed},
                    {"initial", {{"speed", 0.1}}},
                    {"protocol", protocol_keys}});
}

inline void expect_stable_audit(const nlohmann::json& r) {
  const nlohmann::json& a = r["audit"];
  EXPECT_NEAR(a["contact_pressure"].get<double>(), 1e-5, 0.05e-5);
  EXPECT_LE(a["kinetic_over_elastic"].get<double>(), 1e-3);
  EXPECT_LE(a["max_net_force_over_mean_contact_force"].get<double>(), 1e-2);
}


/// Runs on without compression and without drag: a stable packing keeps its z and P.
inline void expect_stable_on(Packed& p) {
  const double z_before = p.result["coordination"]["z_no_rattlers"].get<double>();
  const double p_before = p.result["stress"]["pressure_kn_units"].get<double>();
  p.sim.mutable_settings().drag_time = 0.0;
  p.sim.run(static_cast<std::int64_t>(5.0 / p.sim.settings().dt));
  const nlohmann::json after = measure_packing(p.sim);
  EXPECT_NEAR(after["coordination"]["z_no_rattlers"].get<double>(), z_before, 0.05);
  EXPECT_NEAR(after["stress"]["pressure_kn_units"].get<double>(), p_before, 0.05 * p_before);
}


/// phi and z (rattlers removed) within their bounds, the stopping audit met, and the packing
/// stable when run on without drag.
inline void expect_packed_within(Packed& p, double phi_lo, double phi_hi, double z_lo, double z_hi) {
  const double phi = p.result["packing_fraction"]["phi"].get<double>();
  const double z = p.result["coordination"]["z_no_rattlers"].get<double>();
  EXPECT_GE(phi, phi_lo);
  EXPECT_LE(phi, phi_hi);
  EXPECT_GE(z, z_lo);
  EXPECT_LE(z, z_hi);
  expect_stable_audit(p.result);
  expect_stable_on(p);
}

}  // namespace superdem::packing_tests
