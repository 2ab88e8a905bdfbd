// superdem figures RESULTS_OR_CAMPAIGN... [-o DIR]: runs every analysis binary (analysis/, one per
// figure of the study) that has data in a campaign's results, each into DIR/figN/. Several
// campaigns are drawn together (e.g. one flow campaign per shape into one Fig. 4): each binary
// gets every results folder.
//
// The binaries are separate programs (they plot through gnuplot, and each figure can be remade
// alone); they are found beside this executable or in analysis/ beside it (the build tree's
// layout) and started by argument vector (fork + execv), never through a shell. A binary
// that exits 5 has no data for its figure (the campaign has no case of that kind): reported,
// not an error. Any other failure is reported with its exit code and the others still run.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"
#include "cli/commands.hpp"
#include "io/error.hpp"

namespace superdem {

namespace {

namespace fs = std::filesystem;

/// The figures made by analysis binaries, in order: the rendered shapes and packings (1; its
/// panel a needs no results, so it is made for every campaign), packings (2, 3), then flow
/// (4, 5), and the speed/accuracy chart of campaigns run at several fidelities (issue 10). superdem-fig1
/// finds the renderer itself (analysis/fig1.hpp).
const std::vector<std::string> analysis_figures = {"fig1", "fig2", "fig3", "fig4", "fig5", "fidelity"};

/// The analysis binaries' exit code for "no data for this figure" (analysis/figure_main.hpp).
constexpr int exit_no_data = 5;

std::string find_binary(const std::string& figure) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("/proc/self/exe", "cannot find this executable: " + ec.message());
  const std::string name = "superdem-" + figure;
  for (const fs::path& candidate : {self.parent_path() / name, self.parent_path() / "analysis" / name})
    if (fs::exists(candidate) && access(candidate.c_str(), X_OK) == 0) return candidate.string();
  throw Error(name, fmt::format("not found beside {} nor in its analysis/ folder (build it: cmake "
                                "--build <build> --target {})",
                                self.string(), name));
}

int run_binary(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw Error(args[0], std::string("cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error(args[0], std::string("waitpid: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

int figures_command(int argc, char** argv) {
  CLI::App app{"Every figure with data in a campaign's results (analysis binaries, gnuplot)",
               "superdem figures"};
  std::vector<std::string> sources;
  std::string out = "figures";
  std::string results_root = "results";
  bool no_plot = false;
  app.add_option("RESULTS_OR_CAMPAIGN", sources,
                 "a results folder (results/<campaign>, with campaign.json) or a campaign file; several are "
                 "drawn together")
      ->required();
  app.add_option("-o,--output", out, "figures go to DIR/fig1, DIR/fig2, ...")
      ->capture_default_str();
  app.add_option("--results", results_root, "where a campaign file's results are (as campaign run)")
      ->capture_default_str();
  app.add_flag("--no-plot", no_plot,
               "CSV and gnuplot scripts only, no images (Fig. 1: its manifest only)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  std::vector<std::string> folders;
  for (const std::string& source : sources) {
    std::string folder;
    if (fs::is_directory(source)) {
      folder = source;
      if (!fs::exists(fs::path(folder) / "campaign.json"))
        throw Error(source, "has no campaign.json: not a campaign's results folder");
    } else if (fs::is_regular_file(source)) {
      const Campaign campaign = read_campaign(source);
      folder = (fs::path(results_root) / campaign.name).string();
      if (!fs::exists(fs::path(folder) / "campaign.json"))
        throw Error(folder, "no results yet for campaign " + campaign.name +
                                " (superdem campaign run " + source + ")");
    } else {
      throw Error(source, "is neither a results folder nor a campaign file");
    }
    for (const std::string& f : folders)
      if (fs::equivalent(f, folder)) throw Error(source, "names the results folder " + folder + " a second time");
    folders.push_back(folder);
  }
  std::string all;
  for (const std::string& f : folders) all += (all.empty() ? "" : " + ") + f;
  std::vector<std::string> binaries;
  for (const std::string& figure : analysis_figures) binaries.push_back(find_binary(figure));

  int made = 0, failed = 0;
  for (std::size_t k = 0; k < analysis_figures.size(); ++k) {
    const std::string target = (fs::path(out) / analysis_figures[k]).string();
    std::vector<std::string> args = {binaries[k]};
    args.insert(args.end(), folders.begin(), folders.end());
    args.insert(args.end(), {"-o", target});
    if (no_plot) args.push_back("--no-plot");
    const int code = run_binary(args);
    if (code == 0) {
      ++made;
    } else if (code == exit_no_data) {
      fmt::print("superdem figures: {}: no data in {}, skipped\n", analysis_figures[k], all);
    } else {
      ++failed;
      fmt::print(stderr, "superdem figures: {} failed (exit code {})\n", analysis_figures[k], code);
    }
  }
  fmt::print("superdem figures: {} made, {} failed, {} without data, from {} into {}/\n", made,
             failed, analysis_figures.size() - made - failed, all, out);
  return failed > 0 ? 1 : 0;
}

}  // namespace superdem
