// superdem run CASE.json [--restart FILE] [-o DIR]: one simulation, logged, checkpointed and
// resumable. A plain `run` in a folder that holds checkpoints resumes from the newest good one.
// Exit codes: 0 finished; 2 bad input; 4 the protocol did not finish within the case's `steps`
// (a checkpoint is written: raise `steps` and run again to go on); 75 stopped by SIGTERM/SIGINT
// after writing a checkpoint. While it runs, `progress.json` in the output folder says how far
// it is (rewritten atomically about once a second) for `superdem campaign status`.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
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
#include "protocols/driver.hpp"

namespace superdem {

namespace {

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }

constexpr int exit_stopped = 75;     // EX_TEMPFAIL: try again (resume) later
constexpr int exit_unfinished = 4;   // the protocol needs more steps than the case allows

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

}  // namespace

int run_command(int argc, char** argv) {
  CLI::App app{"Run one simulation case (resumes from the output folder's newest good checkpoint)", "superdem run"};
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
  // Every input is checked before anything is written.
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
  Simulation sim(std::move(state), config.settings);

  if (overwrite) {
    for (const char* name : {"result.json", "log.txt", "progress.json"}) std::filesystem::remove(folder.file(name));
    std::filesystem::remove_all(folder.checkpoint_folder());
    std::filesystem::remove_all(folder.snapshot_folder());
  }
  std::filesystem::create_directories(folder.path());
  write_atomically(folder.file("case.json"), config.resolved.dump(2) + "\n");
  std::size_t spheres = 0;
  for (int s : sim.state().bodies.shape) spheres += sim.state().shapes[s].spheres.size();
  std::string header;
  if (resumed) {
    folder.truncate_log_after(sim.state().step);
    for (const std::string& r : refusals) header += "# refused checkpoint: " + r + "\n";
    header += fmt::format("# resumed at step {} from a checkpoint of superdem {}\n", sim.state().step,
                          resumed->info.code_version);
  } else {
    header = fmt::format(
        "# superdem {} case {}: {} bodies, {} spheres, dt {:.6g} (t_c/{:.1f}), {}, box {:.6g} x {:.6g} x {:.6g}\n"
        "#{:>9} {:>12} {:>13} {:>13} {:>13} {:>13} {:>9} {:>9}\n",
        SUPERDEM_VERSION, config.name, sim.state().bodies.size(), spheres, config.settings.dt,
        config.resolved["contact_time"].get<double>() / config.settings.dt,
        config.protocol.is_null() ? fmt::format("{} steps", config.steps)
                                  : "protocol " + config.protocol["type"].get<std::string>(),
        sim.state().box.length.x(),
        sim.state().box.length.y(), sim.state().box.length.z(), "step", "time", "KE_trans", "KE_rot", "E_elastic",
        "pressure", "contacts", "bodypairs");
  }
  std::FILE* log = std::fopen(folder.file("log.txt").c_str(), resumed ? "a" : "w");
  if (!log) throw Error(folder.file("log.txt"), "cannot write the log");
  auto emit = [&](const std::string& text) {
    for (std::FILE* f : {stdout, log}) {
      std::fputs(text.c_str(), f);
      std::fflush(f);
    }
  };
  emit(header);
  if (!resumed) emit(log_line(sim.observe()));

  auto checkpoint = [&] {
    const CheckpointInfo info{SUPERDEM_VERSION, config.resolved.dump(), digest, driver->state_json().dump()};
    return folder.write_checkpoint_verified(sim.snapshot(), info, config.checkpoint_keep);
  };
  std::vector<SnapshotFrame> frames = list_snapshots(folder.snapshot_folder());
  std::erase_if(frames, [&](const SnapshotFrame& f) { return f.step > sim.state().step; });
  auto snapshot = [&](bool contacts) {
    const SnapshotFrame frame = write_snapshot(folder.snapshot_folder(), sim.snapshot(), contacts);
    std::erase_if(frames, [&](const SnapshotFrame& f) { return f.step == frame.step; });
    frames.push_back(frame);
    write_xdmf(folder.snapshot_folder(), frames);
  };

  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last_checkpoint = start;
  auto last_progress = start - std::chrono::seconds(10);
  const std::int64_t first_step = sim.state().step;
  std::string phase = driver->phase();
  auto write_progress = [&](const std::string& shown_phase) {
    const double seconds = std::chrono::duration<double>(clock::now() - start).count();
    const std::optional<double> fraction = driver->fraction(sim);
    const nlohmann::json progress = {
        {"phase", shown_phase},
        {"step", sim.state().step},
        {"time", sim.state().time},
        {"fraction", fraction ? nlohmann::json(*fraction) : nlohmann::json(nullptr)},
        {"steps_per_second", (sim.state().step - first_step) / std::max(seconds, 1e-9)},
        {"updated", std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count()}};
    write_atomically(folder.file("progress.json"), progress.dump() + "\n");
    last_progress = clock::now();
  };
  while (!driver->finished(sim)) {
    if (sim.state().step >= config.steps) {
      const std::string file = checkpoint();
      emit(fmt::format("# the protocol has not finished after the case's {} steps (phase {}); checkpoint {}; "
                       "raise \"steps\" and run again to go on\n",
                       config.steps, driver->phase(), file));
      write_progress("unfinished");
      std::fclose(log);
      return exit_unfinished;
    }
    const std::int64_t before = sim.state().step;
    driver->advance(sim);
    const std::int64_t step = sim.state().step;
    // Drivers advance by blocks of steps; an event is due when the block crossed its multiple.
    auto due = [&](std::int64_t every) { return every > 0 && step / every != before / every; };
    if (driver->phase() != phase) {
      phase = driver->phase();
      emit(fmt::format("# step {}: phase {}\n", step, phase));
    }
    const bool finished = driver->finished(sim);
    if (due(config.log_interval) || finished || step == config.steps) emit(log_line(sim.observe()));
    if (due(config.snapshot_every_steps)) snapshot(config.snapshot_contacts);
    const bool by_steps = due(config.checkpoint_every_steps);
    const auto now = clock::now();
    const bool by_clock = config.checkpoint_every_minutes > 0 &&
                          now - last_checkpoint > std::chrono::duration<double, std::ratio<60>>(config.checkpoint_every_minutes);
    if (stop_requested) {
      const std::string file = checkpoint();
      emit(fmt::format("# stopped by a signal at step {}; checkpoint {}\n", step, file));
      write_progress("stopped");
      std::fclose(log);
      return exit_stopped;
    }
    if ((by_steps || by_clock) && !finished) {
      checkpoint();
      last_checkpoint = clock::now();
    }
    if (now - last_progress > std::chrono::seconds(1)) write_progress(phase);
  }
  if (driver->final_snapshot()) snapshot(true);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::int64_t done = sim.state().step - first_step;
  const std::string final_checkpoint = checkpoint();
  std::fclose(log);
  nlohmann::json result = {
      {"code_version", SUPERDEM_VERSION},
      {"case", config.resolved},
      {"case_digest", digest},
      {"bodies", sim.state().bodies.size()},
      {"spheres", spheres},
      {"final", observation_json(sim.observe())},
      {"protocol", config.protocol.is_null() ? nlohmann::json(nullptr) : config.protocol["type"]},
      {"final_checkpoint", std::filesystem::path(final_checkpoint).filename().string()},
      {"performance",
       {{"wall_seconds_last_segment", seconds},
        {"steps_last_segment", done},
        {"steps_total", sim.state().step},
        {"simulated_time", sim.state().time},
        {"steps_per_second", done / std::max(seconds, 1e-12)},
        {"sphere_steps_per_second", static_cast<double>(done) * spheres / std::max(seconds, 1e-12)},
        {"list_builds", sim.list_builds()},
        {"candidate_pairs", sim.candidate_pairs()}}}};
  if (!config.protocol.is_null()) result[config.protocol["type"].get<std::string>()] = driver->result(sim);
  write_progress("finished");
  write_atomically(folder.file("result.json"), result.dump(2) + "\n");
  fmt::print("# {} steps in {:.3f} s: {:.4g} steps/s, {:.4g} sphere-steps/s; result in {}\n", done, seconds,
             done / std::max(seconds, 1e-12), static_cast<double>(done) * spheres / std::max(seconds, 1e-12),
             folder.file("result.json"));
  return 0;
}

}  // namespace superdem
