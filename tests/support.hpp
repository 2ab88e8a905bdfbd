#pragma once
// Small scene builders shared by the tests.
#include <string>

#include "dynamics/simulation.hpp"
#include "geometry/shape.hpp"
#include "geometry/superball.hpp"
#include "io/shape_file.hpp"
#include "state/system_state.hpp"

namespace superdem::scenes {

/// The anchors' grid-filled clump with LAMMPS' header mass and inertia.
inline Shape anchor_clump(const std::string& stem) {
  const std::string file = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps/clumps/" + stem + ".txt";
  ClumpFile c = read_clump_file(file);
  return make_shape(stem, c.spheres, *c.mass, Vec3::Zero(), Mat3(c.inertia->asDiagonal()), file);
}

/// One of the builder's committed clumps (clumps/<stem>.txt) with the ideal superball's mass and
/// inertia, as the engine's `ideal` mass mode gives them.
inline Shape builder_clump(const std::string& stem, double s) {
  const std::string file = std::string(SUPERDEM_SOURCE_DIR) + "/clumps/" + stem + ".txt";
  const ClumpFile c = read_clump_file(file);
  const double moment = superball_principal_moment(s);
  return make_shape(stem, c.spheres, superball_volume(s), Vec3::Zero(), Mat3(Vec3::Constant(moment).asDiagonal()), file);
}

/// An open (non-periodic) box large enough for a few bodies near the origin.
inline SystemState open_state(std::vector<Shape> shapes, double half = 50.0) {
  SystemState s;
  s.shapes = std::move(shapes);
  s.box.lo = Vec3::Constant(-half);
  s.box.length = Vec3::Constant(2 * half);
  s.box.periodic = {false, false, false};
  return s;
}

}  // namespace superdem::scenes

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <vector>

namespace superdem::scenes {

/// Starts a program by argument vector (never a shell), stdout/stderr to `log`; returns its pid.
inline pid_t spawn(const std::vector<std::string>& args, const std::string& log = "/dev/null") {
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* out = std::freopen(log.c_str(), "a", stdout);
    (void)out;
    dup2(fileno(stdout), fileno(stderr));
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits for a child; returns its exit code, or 128 + signal if a signal ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline int run_program(const std::vector<std::string>& args, const std::string& log = "/dev/null") {
  return wait_for(spawn(args, log));
}

inline std::string slurp(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A fresh, empty folder under the build's temporary area.
inline std::string fresh_folder(const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / ("superdem-test-" + name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

}  // namespace superdem::scenes
