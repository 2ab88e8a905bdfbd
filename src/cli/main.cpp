// superdem: the command. Dispatches to the subcommands; any superdem::Error becomes one line on
// stderr and exit code 2 (usage and input errors), anything else exit code 3.
#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli/commands.hpp"
#include "io/error.hpp"
#include "version/version.hpp"

namespace {

void usage() {
  fmt::print("superdem {}", superdem::code_version());
  std::puts(
      ": rigid clumps of spheres with frictional contacts\n\n"
      "usage: superdem <command> [options]   (superdem <command> --help for each)\n\n"
      "  run CASE.json     run one simulation case\n"
      "  campaign          run a campaign's cases (resumable), or show their state\n"
      "  figures RESULTS   every figure with data in a campaign's results (analysis/)\n"
      "  clump             build, check and export a superball clump\n"
      "  bench             the reference scenes, side by side with LAMMPS where installed\n"
      "  version           print the version");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage();
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "run") return superdem::run_command(argc - 1, argv + 1);
    if (command == "clump") return superdem::clump_command(argc - 1, argv + 1);
    if (command == "bench") return superdem::bench_command(argc - 1, argv + 1);
    if (command == "campaign") return superdem::campaign_command(argc - 1, argv + 1);
    if (command == "figures") return superdem::figures_command(argc - 1, argv + 1);
    if (command == "version" || command == "--version") {
      std::puts(superdem::code_version());
      return 0;
    }
    fmt::print(stderr, "superdem: unknown command \"{}\" (superdem --help lists them)\n", command);
    return 2;
  } catch (const superdem::Error& e) {
    fmt::print(stderr, "superdem {}: error: {}\n", command, e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "superdem {}: internal error: {}\n", command, e.what());
    return 3;
  }
}
