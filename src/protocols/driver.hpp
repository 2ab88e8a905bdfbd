#pragma once
/// What drives a run: a plain run of a case's `steps`, or a protocol (protocols/packing.hpp)
/// that decides when the run is over. The run command (cli/run_command.cpp) owns files, logs,
/// signals and checkpoints; a driver owns only the physics schedule and its own state, which
/// goes into every checkpoint (CheckpointInfo::protocol) so a resumed run continues bit for bit.
/// A driver sees the Engine (serial Simulation or DistributedSimulation): under MPI every rank
/// runs the same driver on its share, and every decision it takes comes from global values
/// (collective, the same bits on every rank), so the drivers of all ranks stay identical.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"

namespace superdem {

class RunDriver {
 public:
  virtual ~RunDriver() = default;
  /// Advances the simulation by at least one step.
  virtual void advance(Engine& sim) = 0;
  virtual bool finished(const Engine& sim) const = 0;
  /// Phase name and progress in [0, 1] (nullopt when unknown) for progress lines.
  virtual std::string phase() const = 0;
  virtual std::optional<double> fraction(const Engine& sim) const = 0;
  /// The driver's state for checkpoints ("{}" for a plain run) and its inverse.
  virtual nlohmann::json state_json() const = 0;
  virtual void restore(const nlohmann::json& state) = 0;
  /// What the driver adds to result.json (measurements of the final state). Collective.
  virtual nlohmann::json result(const Engine& sim) const = 0;
  /// The final state is worth a snapshot with its contacts (for the renderer and analysis).
  virtual bool final_snapshot() const = 0;
};

/// The driver of a protocol object (packing, shear) with the protocols' common surface:
/// advance(Engine&), done(), phase_name(), progress(), state_json(), restore(). Each protocol's
/// driver adds only its result().
template <class Protocol>
class ProtocolDriver : public RunDriver {
 public:
  explicit ProtocolDriver(Protocol protocol) : protocol_(std::move(protocol)) {}
  void advance(Engine& sim) override { protocol_.advance(sim); }
  bool finished(const Engine&) const override { return protocol_.done(); }
  std::string phase() const override { return protocol_.phase_name(); }
  std::optional<double> fraction(const Engine&) const override { return protocol_.progress(); }
  nlohmann::json state_json() const override { return protocol_.state_json(); }
  void restore(const nlohmann::json& state) override { protocol_.restore(state); }
  bool final_snapshot() const override { return true; }

 protected:
  Protocol protocol_;
};

/// The driver a case asks for.
std::unique_ptr<RunDriver> make_driver(const CaseConfig& config);

/// Every measurement of PHYSICS.md §6 on a (packed) state: phi, z with and without rattlers,
/// sphere contacts per body pair, g(r), contact topology, P(f), the stress tensor, kinetic
/// energy, cubatic order and the stability audit. Collective (it gathers the global state).
nlohmann::json measure_packing(const Engine& sim);

}  // namespace superdem
