#include "fig1.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <regex>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "io/checkpoint.hpp"
#include "io/error.hpp"
#include "io/snapshot_read.hpp"
#include "output.hpp"

namespace superdem::analysis {

namespace fs = std::filesystem;

namespace {

/// The step of `<stem>_<digits>.h5`, or none when the name is not of that form.
std::optional<long long> step_of(const fs::path& file, const std::string& stem) {
  const std::string name = file.filename().string();
  const std::string prefix = stem + "_";
  if (name.size() <= prefix.size() + 3 || name.compare(0, prefix.size(), prefix) != 0 ||
      file.extension() != ".h5")
    return std::nullopt;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 3);
  if (digits.empty() || digits.size() > 18) return std::nullopt;
  for (char c : digits)
    if (c < '0' || c > '9') return std::nullopt;
  return std::stoll(digits);
}

/// The bodies of a final state, read (and so checked) by the library; its step must be the
/// step its name says, since the name chose it.
long bodies_in_state(const std::string& file) {
  const fs::path path(file);
  const bool checkpoint = path.parent_path().filename() == "checkpoints";
  const long long named = *step_of(path, checkpoint ? "checkpoint" : "snapshot");
  long long step = 0;
  long bodies = 0;
  if (checkpoint) {
    const Checkpoint c = read_checkpoint(file);
    step = c.state.step;
    bodies = static_cast<long>(c.state.bodies.size());
  } else {
    const Snapshot s = read_snapshot(file);
    step = s.step;
    bodies = static_cast<long>(s.bodies.size());
  }
  if (step != named)
    throw Error(file, fmt::format("holds step {}, not the step {} of its name", step, named));
  if (bodies == 0) throw Error(file, "holds no bodies");
  return bodies;
}

struct RendererRun {
  int exit_code = 0;
  std::string messages;  ///< what it wrote on stderr
};

/// Runs the renderer by argument vector with its stderr captured (and then passed through).
RendererRun run_renderer(const std::vector<std::string>& args) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw Error(args[0], std::string("cannot make a pipe: ") + std::strerror(errno));
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    throw Error(args[0], std::string("cannot fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);  // dup2 clears close-on-exec on the copy
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  RendererRun run;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n > 0) {
      run.messages.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error(args[0], std::string("waitpid: ") + std::strerror(errno));
  run.exit_code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  std::fputs(run.messages.c_str(), stderr);
  return run;
}

/// One image of the manifest.
struct Fig1Image {
  std::string panel;      ///< a, b, c
  std::string file;       ///< the image's name in the figure's folder
  std::string colour_by;  ///< orientation, contacts; empty for panel a
  std::string case_id;    ///< empty for panel a
  std::string mu;         ///< the case's mu; empty for panel a
  std::string source;     ///< the clump files (joined by ';') or the state file
  long bodies = 0;
  std::vector<std::string> render_args;         ///< after the renderer's path
  long spheres_drawn = -1, spheres_given = -1;  ///< from the renderer's summary; -1 not rendered
};

void render_image(const std::string& renderer, Fig1Image& image) {
  std::vector<std::string> args = {renderer};
  args.insert(args.end(), image.render_args.begin(), image.render_args.end());
  const RendererRun run = run_renderer(args);
  const std::string what =
      fmt::format("superdem-render drawing panel {} ({})", image.panel, image.file);
  if (run.exit_code == 127) throw Error(renderer, "could not be started");
  // Exit 2 is the renderer's "bad input": a damaged state or clump file, so ours too.
  if (run.exit_code == 2) throw Error(image.source, what + " refused it (its message is above)");
  if (run.exit_code != 0)
    throw std::runtime_error(
        fmt::format("{} failed with exit code {} (its messages are above)", what, run.exit_code));
  static const std::regex summary(R"(; (\d+) bodies, spheres (\d+) of (\d+) drawn)");
  std::smatch m;
  if (!std::regex_search(run.messages, m, summary))
    throw std::runtime_error(what + ": no summary line on its stderr");
  const long drawn_bodies = std::stol(m[1].str());
  if (drawn_bodies != image.bodies)
    throw std::runtime_error(fmt::format("{}: it drew {} bodies, the source holds {}", what,
                                         drawn_bodies, image.bodies));
  image.spheres_drawn = std::stol(m[2].str());
  image.spheres_given = std::stol(m[3].str());
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string manifest(const std::vector<Fig1Image>& images, bool plot) {
  std::string text =
      "panel,image,colour_by,case,mu,source,bodies,rendered,spheres_drawn,spheres_given\n";
  for (const Fig1Image& i : images)
    text += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", i.panel, csv_field(i.file), i.colour_by,
                        csv_field(i.case_id), i.mu, csv_field(i.source), i.bodies, plot ? 1 : 0,
                        plot ? std::to_string(i.spheres_drawn) : "",
                        plot ? std::to_string(i.spheres_given) : "");
  return text;
}

}  // namespace

std::vector<std::string> fig1_clump_files(const std::string& clumps_folder) {
  // The study's fills (PHYSICS.md §2; clumps/README.md): the sphere is one sphere.
  const std::vector<std::string> names = {"s2.txt", "s2.5_f0.9866.txt", "s3_f0.976.txt",
                                          "s4.5_f0.9674.txt", "s6_f0.9633.txt"};
  std::vector<std::string> files;
  for (const std::string& name : names) {
    const fs::path file = fs::path(clumps_folder) / name;
    if (!fs::is_regular_file(file))
      throw Error(file.string(), "not found (the committed clumps; --clumps names their folder)");
    files.push_back(file.string());
  }
  return files;
}

std::string final_state_file(const std::string& case_folder) {
  std::optional<long long> best_step;
  std::string best;
  bool best_is_snapshot = false;
  const std::vector<std::pair<std::string, std::string>> kinds = {{"snapshots", "snapshot"},
                                                                  {"checkpoints", "checkpoint"}};
  for (const auto& [sub, stem] : kinds) {
    const fs::path dir = fs::path(case_folder) / sub;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
      const std::optional<long long> step = step_of(e.path(), stem);
      if (!step || !e.is_regular_file()) continue;
      const bool snapshot = stem == "snapshot";
      // Highest step; on a tie the snapshot (make_images.sh's text sort of "step path").
      if (!best_step || *step > *best_step ||
          (*step == *best_step && snapshot && !best_is_snapshot)) {
        best_step = step;
        best = e.path().string();
        best_is_snapshot = snapshot;
      }
    }
  }
  return best;
}

Fig1Packing find_fig1_packing(const CampaignResults& results, double mu,
                              std::vector<SkippedCase>& skipped) {
  for (const PackingCase& p : results.packings) {
    if (std::abs(p.s - 6.0) > 1e-12 || p.mu != mu) continue;
    const std::string folder = fs::path(p.result_file).parent_path().string();
    const std::string state = final_state_file(folder);
    if (state.empty()) {
      skipped.push_back(
          {p.id, "no snapshot or checkpoint to draw (snapshots/, checkpoints/ empty)"});
      continue;
    }
    Fig1Packing found;
    found.packing = &p;
    found.state_file = state;
    found.bodies = bodies_in_state(state);
    return found;
  }
  return {};
}

std::string find_renderer(const Fig1Options& options, const std::string& self) {
  if (!options.renderer.empty()) {
    if (!fs::is_regular_file(options.renderer) || access(options.renderer.c_str(), X_OK) != 0)
      throw Error(options.renderer, "is not an executable (--renderer)");
    return options.renderer;
  }
  const fs::path here = fs::path(self).parent_path();
  const std::vector<fs::path> candidates = {here / "superdem-render",
                                            here / ".." / "render" / "superdem-render"};
  for (const fs::path& c : candidates)
    if (fs::is_regular_file(c) && access(c.c_str(), X_OK) == 0)
      return c.lexically_normal().string();
  throw Error(
      "superdem-render",
      fmt::format("not found beside {} nor in ../render/ (build it: cmake --build <build> --target "
                  "superdem-render; or give --renderer, or --no-plot for the manifest alone)",
                  self));
}

int write_fig1(const CampaignResults& results, const std::string& folder, bool plot,
               const Fig1Options& options, const std::string& program) {
  if (options.shapes_width < 1 || options.packing_size < 1 || options.supersample < 1)
    throw Error("--size", "image sizes and supersampling must be at least 1");
  // Every input first: nothing is drawn from half-checked data.
  const std::vector<std::string> clumps = fig1_clump_files(options.clumps_folder);
  std::vector<SkippedCase> skipped;
  const Fig1Packing mu0 = find_fig1_packing(results, 0.0, skipped);
  const Fig1Packing mu1 = find_fig1_packing(results, 1.0, skipped);
  for (const SkippedCase& s : skipped)
    fmt::print("{}: skipped case {}: {}\n", program, s.id, s.reason);
  std::string renderer;
  if (plot) {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw Error("/proc/self/exe", "cannot find this executable: " + ec.message());
    renderer = find_renderer(options, self.string());
  }

  const std::string ss = std::to_string(options.supersample);
  std::vector<Fig1Image> images;
  // Panel a: the arguments of make_images.sh.
  {
    Fig1Image a;
    a.panel = "a";
    a.file = "fig1a_shapes.png";
    std::string joined;
    for (const std::string& c : clumps) joined += (joined.empty() ? "" : ";") + c;
    a.source = joined;
    a.bodies = static_cast<long>(clumps.size());
    a.render_args = {"clump"};
    a.render_args.insert(a.render_args.end(), clumps.begin(), clumps.end());
    for (const std::string& arg :
         {std::string("--surface"), std::string("--labels"), std::string("--size"),
          std::to_string(options.shapes_width), std::string("--supersample"), ss, std::string("-o"),
          (fs::path(folder) / a.file).string()})
      a.render_args.push_back(arg);
    images.push_back(a);
  }
  // Panels b, c: by orientation, and by contact count on one scale 0..12 so that the two
  // frictions compare (make_images.sh).
  const std::string size = std::to_string(options.packing_size);
  const std::vector<std::tuple<std::string, std::string, const Fig1Packing*>> panels = {
      {"b", "0", &mu0}, {"c", "1", &mu1}};
  for (const auto& [panel, mu, found] : panels) {
    if (!found->packing) continue;
    for (const std::string colour : {"orientation", "contacts"}) {
      Fig1Image i;
      i.panel = panel;
      i.file = "fig1" + panel + "_s6_mu" + mu + (colour == "contacts" ? "_contacts" : "") + ".png";
      i.colour_by = colour;
      i.case_id = found->packing->id;
      i.mu = mu;
      i.source = found->state_file;
      i.bodies = found->bodies;
      i.render_args = {"packing", found->state_file, "--colour-by", colour};
      if (colour == "contacts") i.render_args.insert(i.render_args.end(), {"--range", "0", "12"});
      i.render_args.insert(i.render_args.end(),
                           {"--size", size, size, "--supersample", ss, "--margin", "0.05", "-o",
                            (fs::path(folder) / i.file).string()});
      images.push_back(i);
    }
  }
  if (!mu0.packing && !mu1.packing)
    fmt::print("{}: panels b, c skipped: no finished s = 6 packing at mu = 0 or mu = 1 in {}\n",
               program, results.folder);
  else if (!mu0.packing || !mu1.packing)
    fmt::print("{}: panel {} skipped: no finished s = 6 packing at mu = {} in {}\n", program,
               mu0.packing ? "c" : "b", mu0.packing ? "1" : "0", results.folder);

  make_folder(folder);
  if (plot)
    for (Fig1Image& image : images) render_image(renderer, image);
  write_text(folder, "fig1.csv", manifest(images, plot));
  return 1 + (mu0.packing ? 1 : 0) + (mu1.packing ? 1 : 0);
}

}  // namespace superdem::analysis
