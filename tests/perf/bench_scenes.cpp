// The reference scenes, side by side with LAMMPS: the same as `superdem bench` (same options),
// as a stand-alone benchmark binary of tests/perf/.
#include <cstdio>

#include "cli/commands.hpp"
#include "io/error.hpp"

int main(int argc, char** argv) {
  try {
    return superdem::bench_command(argc, argv);
  } catch (const superdem::Error& e) {
    std::fprintf(stderr, "bench_scenes: error: %s\n", e.what());
    return 2;
  }
}
