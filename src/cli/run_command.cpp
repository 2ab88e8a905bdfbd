// superdem run CASE.json [--restart FILE] [-o DIR]: one simulation, logged, checkpointed and
// resumable. A plain `run` in a folder that holds checkpoints resumes from the newest good one.
// Exit codes: 0 finished; 2 bad input; 4 the protocol did not finish within the case's `steps`
// (a checkpoint is written: raise `steps` and run again to go on); 5 the runtime guard stopped
// an unsound run (non-finite values, a deep overlap, energy growth, or the engine's own error)
// after writing a checkpoint of the last good state; 75 stopped by SIGTERM/SIGINT/SIGUSR1 after
// writing a checkpoint. While it runs, `progress.json` in the output folder says how far it is
// (rewritten atomically about once a second) for `superdem campaign status`.
//
// Under `mpirun -n N` (N > 1) the case runs on the distributed engine (parallel/): every rank
// reads the case and builds the same global start, each keeps its share; rank 0 alone writes
// the folder (log, progress, checkpoints gathered from every rank, snapshots, result). Every
// decision that ends or interrupts the loop (protocol, steps, signals, the checkpoint clock) is
// taken from global values, so all ranks leave the loop together. An error seen by one rank
// after the engine started ends every rank (MPI_Abort with the error's exit code). On one rank
// (serial, or mpirun -n 1) the serial engine runs, bit for bit the same trajectory.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

#include "cli/commands.hpp"
#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "io/error.hpp"
#include "io/json_reader.hpp"
#include "io/run_folder.hpp"
#include "io/snapshot.hpp"
#include "dynamics/guard.hpp"
#include "parallel/distributed_simulation.hpp"
#include "parallel/mpi_session.hpp"
#include "protocols/driver.hpp"
#include "version/version.hpp"

namespace superdem {

namespace {

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }

constexpr int exit_stopped = 75;     // EX_TEMPFAIL: try again (resume) later
constexpr int exit_unfinished = 4;   // the protocol needs more steps than the case allows
constexpr int exit_unsound = 5;      // the runtime guard stopped the run (last good state checkpointed)

nlohmann::json observation_json(const Observation& o) {
  return {{"step", o.step},
          {"time", o.time},
          {"kinetic_translational", o.kinetic.translational},
          {"kinetic_rotational", o.kinetic.rotational},
          {"elastic_energy", o.elastic_energy},
          {"pressure", o.pressure},
          {"sphere_contacts", o.sphere_contacts},
          {"body_contacts", o.body_contacts},
          {"wall_contacts", o.wall_contacts},
          {"momentum", {o.momentum.x(), o.momentum.y(), o.momentum.z()}}};
}

std::string log_line(const Observation& o) {
  return fmt::format("{:>10} {:>12.6g} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>9} {:>9}\n", o.step, o.time,
                     o.kinetic.translational, o.kinetic.rotational, o.elastic_energy, o.pressure, o.sphere_contacts,
                     o.body_contacts);
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  {
    std::ofstream f(partial);
    f << text;
    if (!f) throw Error(partial, "cannot write");
  }
  std::filesystem::rename(partial, path);
}

/// Decisions every rank must share, from every rank's flags in one collective (serial: as is).
struct SharedFlags {
  bool stop = false, checkpoint_clock = false;
};
SharedFlags share(const std::optional<MpiSession>& mpi, SharedFlags local) {
  if (!mpi || mpi->size() == 1) return local;
  int mine[2] = {local.stop ? 1 : 0, local.checkpoint_clock ? 1 : 0}, any[2] = {0, 0};
  if (MPI_Allreduce(mine, any, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD) != MPI_SUCCESS) throw Error("MPI", "MPI_Allreduce failed");
  return {any[0] != 0, any[1] != 0};
}

int run_case(const std::string& case_file, std::string output, const std::string& restart, bool overwrite,
             const std::optional<MpiSession>& mpi, bool& engine_started) {
  const bool root = !mpi || mpi->root();
  const int ranks = mpi ? mpi->size() : 1;
  // Every input is checked before anything is written (on every rank: the same inputs, the
  // same verdict, so every rank returns the same error before any collective).
  const nlohmann::json json = read_json_file(case_file);
  const std::string base = std::filesystem::path(case_file).parent_path().string();
  const CaseConfig config = read_case(json, base.empty() ? "." : base);
  const std::string digest = case_digest(config);
  if (output.empty()) output = "results/" + config.name;
  const RunFolder folder(output);
  if (std::filesystem::exists(folder.file("result.json")) && !overwrite)
    throw Error(folder.file("result.json"), "this case has finished already; pass --overwrite to run it again");

  std::optional<Checkpoint> resumed;
  std::vector<std::string> refusals;
  if (!restart.empty()) {
    resumed = read_checkpoint(restart, digest);
  } else if (!overwrite) {
    resumed = folder.newest_good_checkpoint(digest, refusals);
    if (!resumed && !refusals.empty())
      throw Error(folder.checkpoint_folder(), fmt::format("no checkpoint here can be used ({}); move them away or pass "
                                                          "--overwrite to start afresh",
                                                          fmt::join(refusals, "; ")));
  }
  if (resumed && config.steps_given && resumed->state.step > config.steps)
    throw Error(restart.empty() ? folder.path() : restart,
                fmt::format("the checkpoint is at step {}, past the case's {} steps", resumed->state.step, config.steps));
  std::unique_ptr<RunDriver> driver = make_driver(config);
  if (resumed) {
    try {
      driver->restore(nlohmann::json::parse(resumed->info.protocol));
    } catch (const nlohmann::json::exception& e) {
      throw Error(restart.empty() ? folder.path() : restart, std::string("the checkpoint's protocol state is not JSON: ") + e.what());
    }
  }
  SystemState state = resumed ? std::move(resumed->state) : initial_state(config);
  std::size_t spheres = 0;
  for (int s : state.bodies.shape) spheres += state.shapes[s].spheres.size();
  const std::size_t bodies = state.bodies.size();
  // The engine: serial on one rank, distributed on more (its constructor checks the
  // decomposition on every rank, with the same error everywhere, before any work).
  std::unique_ptr<Simulation> serial;
  std::unique_ptr<DistributedSimulation> distributed;
  if (ranks > 1)
    distributed = std::make_unique<DistributedSimulation>(state, config.settings, MPI_COMM_WORLD);
  else
    serial = std::make_unique<Simulation>(std::move(state), config.settings);
  Engine& sim = serial ? static_cast<Engine&>(*serial) : static_cast<Engine&>(*distributed);
  engine_started = true;

  if (root) {
    if (overwrite) {
      for (const char* name : {"result.json", "log.txt", "progress.json"}) std::filesystem::remove(folder.file(name));
      std::filesystem::remove_all(folder.checkpoint_folder());
      std::filesystem::remove_all(folder.snapshot_folder());
    }
    std::filesystem::create_directories(folder.path());
    write_atomically(folder.file("case.json"), config.resolved.dump(2) + "\n");
  }
  // The runtime guard (dynamics/guard.hpp) reads the serial engine's frames and list; on more
  // ranks it is off (the engine's own errors still stop the run).
  std::optional<RuntimeGuard> guard;
  nlohmann::json guard_driver_state;
  if (serial && config.guard_enabled) {
    GuardSettings g = config.guard;
    g.energy_may_grow = !config.protocol.is_null() || RuntimeGuard::puts_energy_in(*serial);
    guard.emplace(*serial, g);
    guard_driver_state = driver->state_json();
  }
  const std::string engine_line =
      ranks > 1 ? fmt::format("# distributed engine on {} MPI ranks, grid {} x {} x {}; runtime guard off (serial only)\n",
                              ranks, distributed->decomposition().grid()[0], distributed->decomposition().grid()[1],
                              distributed->decomposition().grid()[2])
                : (guard ? fmt::format("# runtime guard every {} steps: overlap > {} of a radius{}\n", guard->settings().interval,
                                       guard->settings().overlap_fraction,
                                       guard->settings().energy_may_grow
                                           ? ""
                                           : fmt::format(", energy growth > {}", guard->settings().energy_growth))
                         : std::string("# runtime guard off\n"));
  std::string header;
  if (resumed) {
    if (root) folder.truncate_log_after(sim.step_count());
    for (const std::string& r : refusals) header += "# refused checkpoint: " + r + "\n";
    header += fmt::format("# resumed at step {} from a checkpoint of superdem {}\n", sim.step_count(),
                          resumed->info.code_version);
    header += engine_line;
  } else {
    header = fmt::format(
        "# superdem {} case {}: {} bodies, {} spheres, dt {:.6g} (t_c/{:.1f}), {}, box {:.6g} x {:.6g} x {:.6g}\n{}"
        "#{:>9} {:>12} {:>13} {:>13} {:>13} {:>13} {:>9} {:>9}\n",
        code_version(), config.name, bodies, spheres, config.settings.dt,
        config.resolved["contact_time"].get<double>() / config.settings.dt,
        config.protocol.is_null() ? fmt::format("{} steps", config.steps)
                                  : "protocol " + config.protocol["type"].get<std::string>(),
        sim.box().length.x(), sim.box().length.y(), sim.box().length.z(), engine_line, "step", "time", "KE_trans",
        "KE_rot", "E_elastic", "pressure", "contacts", "bodypairs");
  }
  std::FILE* log = nullptr;
  if (root) {
    log = std::fopen(folder.file("log.txt").c_str(), resumed ? "a" : "w");
    if (!log) throw Error(folder.file("log.txt"), "cannot write the log");
  }
  auto emit = [&](const std::string& text) {
    if (!root) return;
    for (std::FILE* f : {stdout, log}) {
      std::fputs(text.c_str(), f);
      std::fflush(f);
    }
  };
  auto close_log = [&] {
    if (log) std::fclose(log);
    log = nullptr;
  };
  emit(header);
  if (!resumed) {
    const Observation o = sim.observe();  // collective
    emit(log_line(o));
  }

  // Collective: every rank gathers the state; rank 0 writes it. The file name (rank 0's).
  auto write_checkpoint_of = [&](const SystemState& snapshot, const nlohmann::json& driver_state) {
    if (!root) return std::string();
    const CheckpointInfo info{code_version(), config.resolved.dump(), digest, driver_state.dump()};
    return folder.write_checkpoint_verified(snapshot, info, config.checkpoint_keep);
  };
  auto checkpoint = [&] { return write_checkpoint_of(sim.snapshot(), driver->state_json()); };
  std::vector<SnapshotFrame> frames;
  if (root) {
    frames = list_snapshots(folder.snapshot_folder());
    std::erase_if(frames, [&](const SnapshotFrame& f) { return f.step > sim.step_count(); });
  }
  auto snapshot = [&](bool contacts) {
    const SystemState global = sim.snapshot();  // collective
    if (!root) return;
    const SnapshotFrame frame = write_snapshot(folder.snapshot_folder(), global, contacts);
    std::erase_if(frames, [&](const SnapshotFrame& f) { return f.step == frame.step; });
    frames.push_back(frame);
    write_xdmf(folder.snapshot_folder(), frames);
  };

  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
  std::signal(SIGUSR1, request_stop);  // what mpirun forwards to its ranks (SIGTERM ends them)
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const std::clock_t cpu_start = std::clock();  // this process's CPU time: the cost on a shared machine
  auto last_checkpoint = start;
  auto last_progress = start - std::chrono::seconds(10);
  const std::int64_t first_step = sim.step_count();
  std::string phase = driver->phase();
  auto write_progress = [&](const std::string& shown_phase) {
    if (!root) return;
    const double seconds = std::chrono::duration<double>(clock::now() - start).count();
    const std::optional<double> fraction = driver->fraction(sim);
    const nlohmann::json progress = {
        {"phase", shown_phase},
        {"step", sim.step_count()},
        {"time", sim.time()},
        {"fraction", fraction ? nlohmann::json(*fraction) : nlohmann::json(nullptr)},
        {"steps_per_second", (sim.step_count() - first_step) / std::max(seconds, 1e-9)},
        {"ranks", ranks},
        {"updated", std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count()}};
    write_atomically(folder.file("progress.json"), progress.dump() + "\n");
    last_progress = clock::now();
  };
  // The guard's verdict: the last good state goes into a checkpoint with the driver's state of
  // that moment, so a resumed run (with a smaller dt, a new case) starts from sound physics.
  auto stop_unsound = [&](const std::string& what) {
    const std::string file = write_checkpoint_of(guard->last_good(), guard_driver_state);
    emit(fmt::format("# {}\n# the last good state (step {}) is in checkpoint {}\n", what, guard->last_good().step, file));
    std::fputs(fmt::format("superdem run: {}\n", what).c_str(), stderr);
    write_progress("unsound");
    close_log();
    return exit_unsound;
  };
  std::int64_t iteration = 0;
  while (!driver->finished(sim)) {
    if (sim.step_count() >= config.steps) {
      const std::string file = checkpoint();
      emit(fmt::format("# the protocol has not finished after the case's {} steps (phase {}); checkpoint {}; "
                       "raise \"steps\" and run again to go on\n",
                       config.steps, driver->phase(), file));
      write_progress("unfinished");
      close_log();
      return exit_unfinished;
    }
    const std::int64_t before = sim.step_count();
    try {
      driver->advance(sim);
    } catch (const Error& e) {
      if (!guard) throw;
      return stop_unsound(fmt::format("the engine stopped at step {}: {}", sim.step_count(), e.what()));
    }
    const std::int64_t step = sim.step_count();
    // Drivers advance by blocks of steps; an event is due when the block crossed its multiple.
    auto due = [&](std::int64_t every) { return every > 0 && step / every != before / every; };
    if (guard && due(guard->settings().interval)) {
      if (const std::optional<GuardViolation> v = guard->check(*serial)) return stop_unsound(v->message);
      guard_driver_state = driver->state_json();
    }
    if (driver->phase() != phase) {
      phase = driver->phase();
      emit(fmt::format("# step {}: phase {}\n", step, phase));
    }
    const bool finished = driver->finished(sim);
    if (due(config.log_interval) || finished || step == config.steps) {
      const Observation o = sim.observe();  // collective
      emit(log_line(o));
    }
    if (due(config.snapshot_every_steps)) snapshot(config.snapshot_contacts);
    const bool by_steps = due(config.checkpoint_every_steps);
    const auto now = clock::now();
    SharedFlags flags{stop_requested != 0,
                      root && config.checkpoint_every_minutes > 0 &&
                          now - last_checkpoint > std::chrono::duration<double, std::ratio<60>>(config.checkpoint_every_minutes)};
    // Under MPI the flags are shared every 16 driver blocks (and at every event): a plain run
    // advances one step per block, and an allreduce per step would cost more than it is worth.
    if (ranks > 1) flags = (++iteration % 16 == 0 || by_steps || finished) ? share(mpi, flags) : SharedFlags{};
    if (flags.stop) {
      const std::string file = checkpoint();
      emit(fmt::format("# stopped by a signal at step {}; checkpoint {}\n", step, file));
      write_progress("stopped");
      close_log();
      return exit_stopped;
    }
    if ((by_steps || flags.checkpoint_clock) && !finished) {
      checkpoint();
      last_checkpoint = clock::now();
    }
    if (now - last_progress > std::chrono::seconds(1)) write_progress(phase);
  }
  if (driver->final_snapshot()) snapshot(true);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::int64_t done = sim.step_count() - first_step;
  const std::string final_checkpoint = checkpoint();
  close_log();
  const Observation final_observation = sim.observe();  // collective
  const std::int64_t list_builds = sim.list_builds();   // the rebuilds are global decisions: every rank's count
  const std::vector<double> summed = sim.sum_over_ranks(
      {static_cast<double>(sim.candidate_pairs()),
       static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC});  // collective
  const double candidates = summed[0], cpu_seconds = summed[1];
  nlohmann::json protocol_result;
  if (!config.protocol.is_null()) protocol_result = driver->result(sim);  // collective
  if (!root) return 0;
  nlohmann::json result = {
      {"code_version", code_version()},
      {"case", config.resolved},
      {"case_digest", digest},
      {"bodies", bodies},
      {"spheres", spheres},
      {"final", observation_json(final_observation)},
      {"protocol", config.protocol.is_null() ? nlohmann::json(nullptr) : config.protocol["type"]},
      {"final_checkpoint", std::filesystem::path(final_checkpoint).filename().string()},
      {"performance",
       {{"wall_seconds_last_segment", seconds},
       {"cpu_seconds_last_segment", cpu_seconds},  // summed over ranks
        {"ranks", ranks},
        {"steps_last_segment", done},
        {"steps_total", sim.step_count()},
        {"simulated_time", sim.time()},
        {"steps_per_second", done / std::max(seconds, 1e-12)},
        {"sphere_steps_per_second", static_cast<double>(done) * spheres / std::max(seconds, 1e-12)},
        {"list_builds", list_builds},
        {"candidate_pairs", static_cast<std::int64_t>(candidates)}}}};
  if (!config.protocol.is_null()) result[config.protocol["type"].get<std::string>()] = protocol_result;
  write_progress("finished");
  write_atomically(folder.file("result.json"), result.dump(2) + "\n");
  fmt::print("# {} steps in {:.3f} s: {:.4g} steps/s, {:.4g} sphere-steps/s; result in {}\n", done, seconds,
             done / std::max(seconds, 1e-12), static_cast<double>(done) * spheres / std::max(seconds, 1e-12),
             folder.file("result.json"));
  return 0;
}

}  // namespace

int run_command(int argc, char** argv) {
  CLI::App app{"Run one simulation case (resumes from the output folder's newest good checkpoint); under mpirun -n N "
               "on N ranks",
               "superdem run"};
  std::string case_file, output, restart;
  bool overwrite = false;
  app.add_option("case", case_file, "the case JSON file")->required();
  app.add_option("-o,--output", output, "output folder (default: results/<case name>)");
  app.add_option("--restart", restart, "continue from this checkpoint file");
  app.add_flag("--overwrite", overwrite, "start afresh, replacing the folder's result, log and checkpoints");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  // MPI only when started by mpirun: a serial run never needs it.
  std::optional<MpiSession> mpi;
  if (launched_by_mpirun()) mpi.emplace(&argc, &argv);
  const bool root = !mpi || mpi->root();
  bool engine_started = false;
  try {
    return run_case(case_file, output, restart, overwrite, mpi, engine_started);
  } catch (const std::exception& e) {
    const bool input_error = dynamic_cast<const Error*>(&e) != nullptr;
    if (mpi && mpi->size() > 1 && engine_started) {
      // One rank's error (a file rank 0 could not write, say) must not leave the others
      // waiting in a collective.
      fmt::print(stderr, "superdem run: {} on rank {}: {}\n", input_error ? "error" : "internal error", mpi->rank(), e.what());
      std::fflush(stderr);
      mpi->abort(input_error ? 2 : 3);
    }
    if (!root) return input_error ? 2 : 3;  // every rank saw the same input error; rank 0 reports it
    throw;
  }
}

}  // namespace superdem
