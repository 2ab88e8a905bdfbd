// Checkpoint size and write/read time for a large clump packing with contacts: the anchors'
// dense s = 6 state (125 clumps of 229 spheres) tiled n x n x n, run a few steps so that its
// contacts carry springs, then written and read back (median of repeats).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "dynamics/simulation.hpp"
#include "io/body_states.hpp"
#include "io/checkpoint.hpp"
#include "io/shape_file.hpp"

using namespace superdem;

int main(int argc, char** argv) {
  const int tiles = argc > 1 ? std::stoi(argv[1]) : 2;
  const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";
  const ClumpFile clump = read_clump_file(anchors + "/clumps/superball_s6.txt");
  SystemState s;
  s.shapes = {make_shape("s6", clump.spheres, *clump.mass, Vec3::Zero(), Mat3(clump.inertia->asDiagonal()), "s6")};
  const BodyStatesFile file = read_body_states(anchors + "/states/bodies_s6.dense.txt");
  const Vec3 lo = file.box->first, length = file.box->second - file.box->first;
  s.box.lo = lo;
  s.box.length = length * tiles;
  std::int64_t id = 1;
  for (int a = 0; a < tiles; ++a)
    for (int b = 0; b < tiles; ++b)
      for (int c = 0; c < tiles; ++c)
        for (const BodyStateRecord& r : file.bodies) {
          const Vec3 shift = length.cwiseProduct(Vec3(a, b, c));
          s.bodies.add(id++, 0, r.position + shift, r.orientation, r.velocity,
                       r.orientation * (r.orientation.conjugate() * r.angular_velocity).cwiseProduct(s.shapes[0].inertia()));
        }
  SimulationSettings settings;
  settings.dt = 1e-4;
  Simulation sim(s, settings);
  sim.run(20);
  const SystemState state = sim.snapshot();
  const std::string dir = std::filesystem::temp_directory_path() / "superdem-checkpoint-io";
  std::filesystem::create_directories(dir);
  const CheckpointInfo info{"bench", "{}", "0", "{}"};
  std::vector<double> writes, reads;
  for (int k = 0; k < 5; ++k) {
    const std::string path = dir + "/c.h5";
    std::filesystem::remove(path);
    auto t0 = std::chrono::steady_clock::now();
    write_checkpoint(path, state, info);
    auto t1 = std::chrono::steady_clock::now();
    read_checkpoint(path);
    auto t2 = std::chrono::steady_clock::now();
    writes.push_back(std::chrono::duration<double>(t1 - t0).count());
    reads.push_back(std::chrono::duration<double>(t2 - t1).count());
  }
  std::sort(writes.begin(), writes.end());
  std::sort(reads.begin(), reads.end());
  std::printf("checkpoint of %zu clumps x %zu spheres, %zu tangential springs: %.2f MB, write %.1f ms (incl. fsync), "
              "read+verify %.1f ms (medians of 5)\n",
              state.bodies.size(), state.shapes[0].spheres.size(), state.contact_history.size(),
              std::filesystem::file_size(dir + "/c.h5") / 1e6, 1e3 * writes[2], 1e3 * reads[2]);
  std::filesystem::remove_all(dir);
  return 0;
}
