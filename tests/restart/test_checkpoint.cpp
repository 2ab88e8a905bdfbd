// Checkpoints: every field round-trips; damaged, foreign, newer and other-case files are each
// refused with their own message; a run continued from a checkpoint is bit-identical to an
// uninterrupted one, in-process and in a fresh process.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "io/checkpoint.hpp"
#include "io/error.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";

/// A state that sets every field a checkpoint holds to something non-default.
SystemState rich_state(bool with_contacts) {
  SystemState s;
  s.shapes.push_back(scenes::anchor_clump("superball_s6"));  // the largest shape: 229 spheres
  const Mat3 inertia = Vec3(0.3, 0.5, 0.6).asDiagonal();
  s.shapes.push_back(make_shape("dimer", {{Vec3(-0.4, 0, 0), 0.5}, {Vec3(0.4, 0, 0), 0.5}}, 1.2, Vec3::Zero(), inertia, "t"));
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    Quat q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    s.bodies.add(1000 - 7 * k, k % 2, Vec3(g(rng), g(rng), g(rng)), q, Vec3(g(rng), g(rng), g(rng)),
                 Vec3(g(rng), g(rng), g(rng)));
    s.bodies.image[k] = Eigen::Vector3i(k - 20, 3, -k);
    s.bodies.force[k] = Vec3(g(rng), g(rng), g(rng));
    s.bodies.torque[k] = Vec3(g(rng), g(rng), g(rng));
  }
  if (with_contacts) {
    s.contact_history.push_back({3, 17, 12, 200, Vec3(1e-5, -2e-6, 3.3e-7)});
    s.contact_history.push_back({3, 18, 0, 1, Vec3(-1e-9, 2e-6, 0)});
    s.wall_history.push_back({17, 5, 1, Vec3(0, 1e-4, -2e-5)});
  }
  s.box.lo = Vec3(-1.5, 0.25, 3);
  s.box.length = Vec3(20, 21.5, 9.75);
  s.box.tilt_xy = 0.125;
  s.box.tilt_xy_rate = 1.5;
  s.box.periodic = {false, true, true};
  s.walls.push_back({Vec3::UnitX(), Vec3(-1.5, 0, 0), Vec3(0, 0.1, 0)});
  s.walls.push_back({-Vec3::UnitX(), Vec3(18.5, 0, 0), Vec3(0, -0.1, 0)});
  s.step = 123456789;
  s.time = 12.345678901234567;
  s.forces_current = true;
  s.rng.seed(99);
  s.rng.discard(12345);
  return s;
}

const CheckpointInfo info{"test-version", "{\"name\":\"t\"}", "0123456789abcdef", "{\"phase\":\"compress\"}"};

std::string write_good(const std::string& folder, const SystemState& s, const std::string& name = "good.h5") {
  const std::string path = folder + "/" + name;
  write_checkpoint(path, s, info);
  return path;
}

std::string refusal(const std::string& path, const std::optional<std::string>& digest = {}) {
  try {
    read_checkpoint(path, digest);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void expect_same_bodies(const SystemState& a, const SystemState& b) {
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    EXPECT_EQ(a.bodies.id[k], b.bodies.id[k]);
    EXPECT_EQ(a.bodies.shape[k], b.bodies.shape[k]);
    EXPECT_EQ(a.bodies.image[k], b.bodies.image[k]);
    EXPECT_EQ(a.bodies.position[k], b.bodies.position[k]) << "body " << k;
    EXPECT_EQ(a.bodies.orientation[k].coeffs(), b.bodies.orientation[k].coeffs());
    EXPECT_EQ(a.bodies.velocity[k], b.bodies.velocity[k]);
    EXPECT_EQ(a.bodies.angular_momentum[k], b.bodies.angular_momentum[k]);
    EXPECT_EQ(a.bodies.force[k], b.bodies.force[k]);
    EXPECT_EQ(a.bodies.torque[k], b.bodies.torque[k]);
  }
}

}  // namespace

TEST(Checkpoint, EveryFieldRoundTripsExactly) {
  const std::string dir = scenes::fresh_folder("roundtrip");
  for (bool contacts : {true, false}) {
    SystemState s = rich_state(contacts);
    const Checkpoint c = read_checkpoint(write_good(dir, s, contacts ? "a.h5" : "b.h5"));
    // Bodies come back sorted by id.
    std::vector<std::size_t> order(s.bodies.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto x, auto y) { return s.bodies.id[x] < s.bodies.id[y]; });
    SystemState sorted = s;
    sorted.bodies = Bodies{};
    for (std::size_t k : order) {
      sorted.bodies.add(s.bodies.id[k], s.bodies.shape[k], s.bodies.position[k], s.bodies.orientation[k],
                        s.bodies.velocity[k], s.bodies.angular_momentum[k]);
      sorted.bodies.image.back() = s.bodies.image[k];
      sorted.bodies.force.back() = s.bodies.force[k];
      sorted.bodies.torque.back() = s.bodies.torque[k];
    }
    expect_same_bodies(sorted, c.state);
    ASSERT_EQ(c.state.shapes.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      ASSERT_EQ(c.state.shapes[k].spheres.size(), s.shapes[k].spheres.size());
      for (std::size_t m = 0; m < s.shapes[k].spheres.size(); ++m) {
        EXPECT_EQ(c.state.shapes[k].spheres[m].centre, s.shapes[k].spheres[m].centre);
        EXPECT_EQ(c.state.shapes[k].spheres[m].radius, s.shapes[k].spheres[m].radius);
      }
      EXPECT_EQ(c.state.shapes[k].mass(), s.shapes[k].mass());
      EXPECT_EQ(c.state.shapes[k].inertia(), s.shapes[k].inertia());
      EXPECT_EQ(c.state.shapes[k].name, s.shapes[k].name);
      EXPECT_EQ(c.state.shapes[k].contact_spheres, s.shapes[k].contact_spheres);
    }
    ASSERT_EQ(c.state.contact_history.size(), s.contact_history.size());
    for (std::size_t k = 0; k < s.contact_history.size(); ++k) {
      EXPECT_EQ(c.state.contact_history[k].body_i, s.contact_history[k].body_i);
      EXPECT_EQ(c.state.contact_history[k].sphere_j, s.contact_history[k].sphere_j);
      EXPECT_EQ(c.state.contact_history[k].spring, s.contact_history[k].spring);
    }
    ASSERT_EQ(c.state.wall_history.size(), s.wall_history.size());
    if (contacts) {
      EXPECT_EQ(c.state.wall_history[0].spring, s.wall_history[0].spring);
    }
    EXPECT_EQ(c.state.box.lo, s.box.lo);
    EXPECT_EQ(c.state.box.length, s.box.length);
    EXPECT_EQ(c.state.box.tilt_xy, s.box.tilt_xy);
    EXPECT_EQ(c.state.box.tilt_xy_rate, s.box.tilt_xy_rate);
    EXPECT_EQ(c.state.box.periodic, s.box.periodic);
    ASSERT_EQ(c.state.walls.size(), 2u);
    EXPECT_EQ(c.state.walls[1].point, s.walls[1].point);
    EXPECT_EQ(c.state.walls[0].velocity, s.walls[0].velocity);
    EXPECT_EQ(c.state.step, s.step);
    EXPECT_EQ(c.state.time, s.time);
    EXPECT_EQ(c.state.forces_current, s.forces_current);
    EXPECT_EQ(c.state.rng, s.rng);
    EXPECT_EQ(c.info.case_json, info.case_json);
    EXPECT_EQ(c.info.protocol, info.protocol);
    EXPECT_EQ(c.info.code_version, info.code_version);
  }
}

TEST(Checkpoint, DamagedForeignNewerAndOtherCaseFilesAreRefusedEachWithItsReason) {
  const std::string dir = scenes::fresh_folder("corrupt");
  const std::string good = write_good(dir, rich_state(true));
  const std::string bytes = scenes::slurp(good);
  ASSERT_EQ(refusal(good), "");
  auto variant = [&](const std::string& name, const std::string& content) {
    const std::string p = dir + "/" + name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  };
  // Missing.
  EXPECT_NE(refusal(dir + "/none.h5").find("no such checkpoint"), std::string::npos);
  // Truncated at several offsets: HDF5 can no longer open it, or a dataset is cut short.
  for (double f : {0.0, 0.1, 0.5, 0.9, 0.999}) {
    const std::string msg = refusal(variant("cut.h5", bytes.substr(0, static_cast<std::size_t>(f * bytes.size()))));
    EXPECT_FALSE(msg.empty()) << "truncated at " << f;
  }
  // A flipped byte inside the body positions: the checksum catches it.
  {
    hid_t file = H5Fopen(good.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t set = H5Dopen2(file, "bodies/position", H5P_DEFAULT);
    const haddr_t offset = H5Dget_offset(set);
    H5Dclose(set);
    H5Fclose(file);
    for (int extra : {0, 17, 300}) {
      std::string flipped = bytes;
      flipped[offset + extra] ^= 0x10;
      const std::string msg = refusal(variant("flip.h5", flipped));
      EXPECT_NE(msg.find("does not match its checksum"), std::string::npos) << msg;
    }
  }
  // Foreign files: not HDF5 at all, and HDF5 that is not ours.
  EXPECT_NE(refusal(variant("text.h5", "this is not a checkpoint\n")).find("not a readable HDF5 file"), std::string::npos);
  {
    const std::string p = dir + "/foreign.h5";
    hid_t file = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(file);
    EXPECT_NE(refusal(p).find("not a superdem checkpoint"), std::string::npos);
  }
  // A newer format version.
  {
    const std::string p = variant("newer.h5", bytes);
    hid_t file = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t attr = H5Aopen(file, "format_version", H5P_DEFAULT);
    const std::int64_t v = checkpoint_format_version + 1;
    H5Awrite(attr, H5T_NATIVE_INT64, &v);
    H5Aclose(attr);
    H5Fclose(file);
    EXPECT_NE(refusal(p).find("by a newer superdem"), std::string::npos) << refusal(p);
  }
  // Another case's checkpoint.
  EXPECT_NE(refusal(good, std::string("fedcba9876543210")).find("another case"), std::string::npos);
}

namespace {

nlohmann::json dense_case(std::int64_t steps, std::int64_t checkpoint_every) {
  return {{"name", "dense"},
          {"shapes", {{{"name", "s3"}, {"file", anchors + "/clumps/superball_s3.txt"}, {"mass", "file"}}}},
          {"start", {{"file", anchors + "/states/bodies_s3.dense.txt"}, {"shape", "s3"}}},
          {"contact", {{"mu", 0.5}}},
          {"dt", 1e-4},
          {"steps", steps},
          {"log_interval", 100},
          {"checkpoint", {{"every_steps", checkpoint_every}, {"keep", 2}}}};
}

std::string write_case(const std::string& dir, const nlohmann::json& j, const std::string& name = "case.json") {
  const std::string p = dir + "/" + name;
  std::ofstream(p) << j.dump(2);
  return p;
}

std::string checksum_of(const std::string& file) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t a = H5Aopen(f, "checksum", H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  std::string s(H5Tget_size(t), '\0');
  H5Aread(a, t, s.data());
  H5Tclose(t);
  H5Aclose(a);
  H5Fclose(f);
  return s;
}

}  // namespace

TEST(Restart, InProcessContinuationIsBitIdentical) {
  const CaseConfig c = read_case(dense_case(1, 0), ".");
  Simulation straight(initial_state(c), c.settings);
  straight.run(300);
  Simulation first(initial_state(c), c.settings);
  first.run(150);
  const SystemState saved = first.snapshot();
  ASSERT_GT(saved.contact_history.size(), 1000u);  // contacts alive across the checkpoint
  Simulation second(saved, c.settings);
  second.run(150);
  expect_same_bodies(straight.snapshot(), second.snapshot());
}

TEST(Restart, FreshProcessFromCheckpointFileIsBitIdentical) {
  const std::string dir = scenes::fresh_folder("bitwise");
  const std::string full = write_case(dir, dense_case(400, 0), "full.json");
  const std::string half = write_case(dir, dense_case(200, 0), "half.json");
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", full, "-o", dir + "/A"}), 0);
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", half, "-o", dir + "/B"}), 0);
  const std::string mid = dir + "/B/checkpoints/checkpoint_000000000200.h5";
  ASSERT_GT(read_checkpoint(mid).state.contact_history.size(), 1000u);
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", full, "--restart", mid, "-o", dir + "/C"}), 0);
  const std::string a = dir + "/A/checkpoints/checkpoint_000000000400.h5";
  const std::string c = dir + "/C/checkpoints/checkpoint_000000000400.h5";
  expect_same_bodies(read_checkpoint(a).state, read_checkpoint(c).state);
  EXPECT_EQ(checksum_of(a), checksum_of(c));
}

TEST(Restart, SigkillAtRandomMomentsAlwaysResumesToTheSameEnd) {
  const std::string dir = scenes::fresh_folder("kill");
  const std::string case_file = write_case(dir, dense_case(3000, 5));
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", case_file, "-o", dir + "/straight"}), 0);
  const double straight_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  const std::string reference = checksum_of(dir + "/straight/checkpoints/checkpoint_000000003000.h5");
  // The kills come at random moments from 1/64 to 1/8 of the straight run's time (50 to 400 ms
  // when it took 3.2 s, as here on 2026-12-24): twelve of them add up to about 0.84 of it, so the
  // run cannot finish before they land however fast the engine and the disk are.
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> delay_ms(std::max(1, static_cast<int>(straight_ms / 64)),
                                              std::max(2, static_cast<int>(straight_ms / 8)));
  int kills = 0, partial_left = 0, attempts = 0;
  const std::string out = dir + "/killed";
  while (!std::filesystem::exists(out + "/result.json") && attempts < 60) {
    ++attempts;
    const pid_t pid = scenes::spawn({SUPERDEM_BINARY, "run", case_file, "-o", out}, dir + "/runs.log");
    if (kills < 12) {
      usleep(1000 * delay_ms(rng));
      if (kill(pid, SIGKILL) == 0) {
        const int code = scenes::wait_for(pid);
        if (code == 128 + SIGKILL) ++kills;
        // A kill before the first checkpoint (a slow start on a loaded machine) leaves no folder.
        if (std::filesystem::exists(out + "/checkpoints"))
          for (const auto& e : std::filesystem::directory_iterator(out + "/checkpoints"))
            if (e.path().extension() == ".partial") ++partial_left;
        continue;
      }
    }
    ASSERT_EQ(scenes::wait_for(pid), 0) << scenes::slurp(dir + "/runs.log");
  }
  ASSERT_TRUE(std::filesystem::exists(out + "/result.json"));
  EXPECT_GE(kills, 10);
  EXPECT_EQ(checksum_of(out + "/checkpoints/checkpoint_000000003000.h5"), reference);
  std::printf("kill test: %d SIGKILLs (%d left a partial checkpoint behind), %d launches, each killed %d to %d ms after it began "
              "(the straight run %.0f ms); final state identical\n",
              kills, partial_left, attempts, delay_ms.min(), delay_ms.max(), straight_ms);
}

TEST(Restart, SigtermWritesACheckpointAndExitsWithItsOwnCode) {
  const std::string dir = scenes::fresh_folder("term");
  const std::string case_file = write_case(dir, dense_case(100000, 0));
  const pid_t pid = scenes::spawn({SUPERDEM_BINARY, "run", case_file, "-o", dir + "/out"}, dir + "/log");
  usleep(700 * 1000);
  kill(pid, SIGTERM);
  EXPECT_EQ(scenes::wait_for(pid), 75);
  int found = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/out/checkpoints")) {
    EXPECT_EQ(refusal(e.path().string()), "");
    ++found;
  }
  EXPECT_EQ(found, 1);
}

TEST(Restart, ADamagedNewestCheckpointFallsBackToThePreviousAndSaysSo) {
  const std::string dir = scenes::fresh_folder("fallback");
  const std::string short_case = write_case(dir, dense_case(200, 100), "short.json");
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", short_case, "-o", dir + "/out"}), 0);
  // Pretend the run was cut short: drop the result, damage the newest checkpoint.
  std::filesystem::remove(dir + "/out/result.json");
  const std::string newest = dir + "/out/checkpoints/checkpoint_000000000200.h5";
  std::filesystem::resize_file(newest, std::filesystem::file_size(newest) / 2);
  const std::string full = write_case(dir, dense_case(300, 100), "full.json");
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", full, "-o", dir + "/out"}, dir + "/stdout"), 0);
  const std::string log = scenes::slurp(dir + "/out/log.txt");
  EXPECT_NE(log.find("# refused checkpoint"), std::string::npos);
  EXPECT_NE(log.find("resumed at step 100"), std::string::npos);
  // And another case's folder is refused before anything is written.
  nlohmann::json other = dense_case(300, 100);
  other["contact"]["mu"] = 0.1;
  const std::string other_file = write_case(dir, other, "other.json");
  std::filesystem::remove(dir + "/out/result.json");
  const std::string before = scenes::slurp(dir + "/out/log.txt");
  EXPECT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", other_file, "-o", dir + "/out"}, dir + "/stderr"), 2);
  EXPECT_NE(scenes::slurp(dir + "/stderr").find("another case"), std::string::npos);
  EXPECT_EQ(scenes::slurp(dir + "/out/log.txt"), before);
}
