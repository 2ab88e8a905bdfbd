// superdem run CASE.json: one simulation, logged, with its result written to the output folder.
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

#include "cli/commands.hpp"
#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "io/error.hpp"
#include "io/json_reader.hpp"

namespace superdem {

namespace {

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

void log_line(std::FILE* out, const Observation& o) {
  fmt::print(out, "{:>10} {:>12.6g} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>9} {:>9}\n", o.step, o.time,
             o.kinetic.translational, o.kinetic.rotational, o.elastic_energy, o.pressure, o.sphere_contacts,
             o.body_contacts);
}

}  // namespace

int run_command(int argc, char** argv) {
  CLI::App app{"Run one simulation case", "superdem run"};
  std::string case_file, output;
  bool overwrite = false;
  app.add_option("case", case_file, "the case JSON file")->required();
  app.add_option("-o,--output", output, "output folder (default: results/<case name>)");
  app.add_flag("--overwrite", overwrite, "replace an existing result in the output folder");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const nlohmann::json json = read_json_file(case_file);
  const std::string base = std::filesystem::path(case_file).parent_path().string();
  CaseConfig config = read_case(json, base.empty() ? "." : base);
  if (output.empty()) output = "results/" + config.name;
  const std::filesystem::path out_dir(output);
  const std::filesystem::path result_file = out_dir / "result.json";
  if (std::filesystem::exists(result_file) && !overwrite)
    throw Error(result_file.string(), "a result exists already; pass --overwrite to replace it");

  SystemState state = initial_state(config);  // all input checked before anything is written
  Simulation sim(std::move(state), config.settings);
  std::filesystem::create_directories(out_dir);
  {
    std::ofstream resolved(out_dir / "case.json");
    resolved << config.resolved.dump(2) << "\n";
  }
  std::FILE* log = std::fopen((out_dir / "log.txt").string().c_str(), "w");
  if (!log) throw Error((out_dir / "log.txt").string(), "cannot write the log");
  std::size_t spheres = 0;
  for (int s : sim.state().bodies.shape) spheres += sim.state().shapes[s].spheres.size();
  const std::string header = fmt::format(
      "# superdem {} case {}: {} bodies, {} spheres, dt {:.6g} (t_c/{:.1f}), {} steps, box {:.6g} x {:.6g} x {:.6g}\n"
      "#{:>9} {:>12} {:>13} {:>13} {:>13} {:>13} {:>9} {:>9}\n",
      SUPERDEM_VERSION, config.name, sim.state().bodies.size(), spheres, config.settings.dt,
      config.resolved["contact_time"].get<double>() / config.settings.dt, config.steps, sim.state().box.length.x(),
      sim.state().box.length.y(), sim.state().box.length.z(), "step", "time", "KE_trans", "KE_rot", "E_elastic",
      "pressure", "contacts", "bodypairs");
  for (std::FILE* f : {stdout, log}) fmt::print(f, "{}", header);
  nlohmann::json series = nlohmann::json::array();
  auto record = [&](const Observation& o) {
    for (std::FILE* f : {stdout, log}) {
      log_line(f, o);
      std::fflush(f);
    }
    series.push_back(observation_json(o));
  };
  record(sim.observe());
  const auto start = std::chrono::steady_clock::now();
  std::int64_t done = 0;
  while (done < config.steps) {
    const std::int64_t chunk = std::min(config.log_interval, config.steps - done);
    sim.run(chunk);
    done += chunk;
    record(sim.observe());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fclose(log);
  nlohmann::json result = {
      {"code_version", SUPERDEM_VERSION},
      {"case", config.resolved},
      {"bodies", sim.state().bodies.size()},
      {"spheres", spheres},
      {"final", observation_json(sim.observe())},
      {"log", series},
      {"performance",
       {{"wall_seconds", seconds},
        {"steps_per_second", done / std::max(seconds, 1e-12)},
        {"sphere_steps_per_second", static_cast<double>(done) * spheres / std::max(seconds, 1e-12)},
        {"list_builds", sim.list_builds()},
        {"candidate_pairs", sim.candidate_pairs()}}}};
  const std::filesystem::path partial = out_dir / "result.json.partial";
  {
    std::ofstream f(partial);
    f << result.dump(2) << "\n";
    if (!f) throw Error(partial.string(), "cannot write the result");
  }
  std::filesystem::rename(partial, result_file);
  fmt::print("# {} steps in {:.3f} s: {:.4g} steps/s, {:.4g} sphere-steps/s; result in {}\n", done, seconds,
             done / std::max(seconds, 1e-12), static_cast<double>(done) * spheres / std::max(seconds, 1e-12),
             result_file.string());
  return 0;
}

}  // namespace superdem
