// superdem-fig1 (analysis/fig1.hpp) on small results folders written here by the library: a
// campaign index with one finished s = 6, mu = 0 packing whose run folder holds snapshots and a
// checkpoint at different steps, beside cases that must not be drawn. Checked against what the
// binary does not compute: the PNGs read back (size asked, pixels that are not background), the
// state make_images.sh's own `last_snapshot` picks from the same folder (run by bash from the
// script's text), the bodies written and the spheres of the clump files, read by the library.
// The renderer runs headless (OSMesa): DISPLAY and WAYLAND_DISPLAY are unset for the children.
#include <gtest/gtest.h>

#ifdef SUPERDEM_FIG1_BINARY

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dynamics/simulation.hpp"
#include "geometry/shape.hpp"
#include "geometry/superball.hpp"
#include "io/checkpoint.hpp"
#include "io/shape_file.hpp"
#include "io/snapshot.hpp"
#include "png_io.hpp"

namespace superdem {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string clumps_folder = std::string(SUPERDEM_SOURCE_DIR) + "/clumps";
const std::string s6_clump = clumps_folder + "/s6_f0.9633.txt";
// 27 bodies: the smallest periodic lattice the contact list takes (a side must exceed twice
// the contact reach, 2.87 a), and quick to render
constexpr int bodies_per_side = 3;
constexpr int fixture_bodies = bodies_per_side * bodies_per_side * bodies_per_side;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("superdem_fig1_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `args` by argument vector with no display in the environment; stdout and stderr go to
/// `log`. Returns the exit code.
int run(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A CSV (no quoted fields in these fixtures) as rows of named fields.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string field;
    while (std::getline(ss, field, ',')) out.push_back(field);
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
  };
  std::string line;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> names = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < names.size() && k < fields.size(); ++k) row[names[k]] = fields[k];
    rows.push_back(row);
  }
  return rows;
}

/// 27 committed s = 6 clumps on a periodic 3 x 3 x 3 lattice, slightly turned each, at
/// `step`; the touching pairs as a run stores them (the state a Simulation makes).
SystemState fixture_state(std::int64_t step) {
  const ClumpFile clump = read_clump_file(s6_clump);
  SystemState s;
  s.shapes.push_back(make_shape("s6", clump.spheres, superball_volume(6.0), Vec3::Zero(),
                                Mat3(Vec3::Constant(superball_principal_moment(6.0)).asDiagonal()),
                                s6_clump));
  const double spacing =
      2.1;  // a little more than the cube's width 2: turned bodies touch at most lightly
  std::int64_t id = 1;
  for (int i = 0; i < bodies_per_side; ++i)
    for (int j = 0; j < bodies_per_side; ++j)
      for (int k = 0; k < bodies_per_side; ++k, ++id) {
        const Vec3 axis = Vec3(1.0 + i, 2.0 - j, 0.5 + k).normalized();
        const Quat q(Eigen::AngleAxisd(0.12 * static_cast<double>(id), axis));
        s.bodies.add(id, 0, spacing * Vec3(i + 0.5, j + 0.5, k + 0.5), q, Vec3::Zero(),
                     Vec3::Zero());
      }
  s.box.lo = Vec3::Zero();
  s.box.length = Vec3::Constant(spacing * bodies_per_side);
  SystemState out = Simulation(s, SimulationSettings{}).snapshot();
  out.step = step;
  out.time = 1e-4 * static_cast<double>(step);
  return out;
}

json result_json(double s, double mu) {
  json shape = {{"name", "body"}, {"file", "clump.txt"}, {"size", 1.0}, {"s", s}};
  return {{"case", {{"contact", {{"mu", mu}}}, {"seed", 1}, {"shapes", json::array({shape})}}},
          {"packing", {{"packing_fraction", {{"phi", 0.6}}}}}};
}

void write_json(const fs::path& file, const json& j) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << j.dump(1) << "\n";
}

/// The run folder of a case: snapshots at steps 50 and 300, a checkpoint at step 200 (whose
/// shapes the snapshots' readers use). The final state is the step-300 snapshot.
void write_run_folder(const fs::path& dir) {
  fs::create_directories(dir / "checkpoints");
  CheckpointInfo info;
  info.code_version = "test";
  info.case_json = R"({"shapes": [{"name": "s6", "s": 6.0, "size": 1.0}]})";
  info.case_digest = digest_hex(info.case_json);
  info.protocol = "{}";
  write_checkpoint((dir / "checkpoints" / "checkpoint_000000000200.h5").string(),
                   fixture_state(200), info);
  write_snapshot((dir / "snapshots").string(), fixture_state(50), true);
  write_snapshot((dir / "snapshots").string(), fixture_state(300), true);
}

struct Fixture {
  fs::path results;      ///< the campaign's results folder
  fs::path final_state;  ///< the state panel b must show
};

/// A campaign: an unfinished s = 6 mu = 0 case first, an s = 3 mu = 0 case and an s = 6
/// mu = 0.1 case (both finished, with run folders: not Fig. 1's), then the one to draw; with
/// `with_s6` false only the s = 3 and the unfinished one.
Fixture make_campaign(const fs::path& root, bool with_s6) {
  Fixture f;
  f.results = root / "results";
  json cases = json::array();
  auto add = [&](const std::string& id, double s, double mu, bool finished, bool states) {
    cases.push_back({{"id", id}, {"parameters", {{"s", s}, {"mu", mu}, {"seed", 1}}}});
    fs::create_directories(f.results / id);
    if (finished) write_json(f.results / id / "result.json", result_json(s, mu));
    if (states) write_run_folder(f.results / id);
  };
  add("s6_low_mu0_seed1", 6, 0, false, false);
  add("s3_low_mu0_seed1", 3, 0, true, true);
  if (with_s6) {
    add("s6_low_mu0.1_seed1", 6, 0.1, true, true);
    add("s6_low_mu0_seed2", 6, 0, true, true);
    f.final_state = f.results / "s6_low_mu0_seed2" / "snapshots" / "snapshot_000000000300.h5";
  }
  write_json(
      f.results / "campaign.json",
      {{"format", "superdem-campaign-index"}, {"campaign", "fig1_fixture"}, {"cases", cases}});
  return f;
}

/// The file make_images.sh's own last_snapshot picks in `case_folder` (its function, taken from
/// the script and run by bash).
std::string script_last_snapshot(const fs::path& case_folder, const fs::path& dir) {
  const std::string script = slurp(fs::path(SUPERDEM_SOURCE_DIR) / "figures" / "make_images.sh");
  const std::size_t begin = script.find("last_snapshot() {");
  const std::size_t end = script.find("\n}\n", begin);
  if (begin == std::string::npos || end == std::string::npos)
    return "(no last_snapshot in make_images.sh)";
  const fs::path log = dir / "last_snapshot.txt";
  const std::string program = script.substr(begin, end + 2 - begin) + "\nlast_snapshot \"$1\"\n";
  if (run({"/bin/bash", "-c", program, "bash", case_folder.string()}, log) != 0)
    return "(bash failed)";
  std::string out = slurp(log);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

/// Pixels that differ from the image's top-left corner (the background) by more than 24 in
/// any channel, as a fraction of the image.
double foreground_fraction(const render::Image& image) {
  const std::uint8_t* background = image.pixel(0, 0);
  long count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      for (int c = 0; c < 3; ++c)
        if (std::abs(int(p[c]) - int(background[c])) > 24) {
          ++count;
          break;
        }
    }
  return static_cast<double>(count) / (static_cast<double>(image.width) * image.height);
}

long spheres_in_clumps() {
  long n = 0;
  for (const char* name :
       {"s2.txt", "s2.5_f0.9866.txt", "s3_f0.976.txt", "s4.5_f0.9674.txt", "s6_f0.9633.txt"})
    n += static_cast<long>(read_clump_file(clumps_folder + "/" + name).spheres.size());
  return n;
}

// Small images (the test's time); the renderer is found by the binary itself (../render/ in the
// build tree) except in the first test, which names it.
const std::vector<std::string> small_images = {"--shapes-width", "480", "--packing-size", "320",
                                               "--supersample",  "1"};

/// superdem-fig1 on `results` into `out` with the test's renderer and small images.
std::vector<std::string> fig1_args(const fs::path& results, const fs::path& out) {
  std::vector<std::string> args = {SUPERDEM_FIG1_BINARY, results.string(), "-o", out.string(), "--renderer",
                                   SUPERDEM_RENDER_BINARY};
  args.insert(args.end(), small_images.begin(), small_images.end());
  return args;
}

TEST(Fig1, PanelsAAndBFromTheFirstFinishedS6Mu0CaseAndItsFinalState) {
  const fs::path dir = scratch("ab");
  const Fixture f = make_campaign(dir, true);
  // the binary's choice is the script's choice
  ASSERT_EQ(script_last_snapshot(f.results / "s6_low_mu0_seed2", dir), f.final_state.string());

  const fs::path out = dir / "fig1";
  const fs::path log = dir / "log.txt";
  std::vector<std::string> args = fig1_args(f.results, out);
  ASSERT_EQ(run(args, log), 0) << slurp(log);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("panel c skipped: no finished s = 6 packing at mu = 1"), std::string::npos)
      << text;
  EXPECT_NE(text.find("skipped case s6_low_mu0_seed1: not finished"), std::string::npos) << text;

  const render::Image a = render::read_png((out / "fig1a_shapes.png").string());
  EXPECT_EQ(a.width, 480);
  // a row of five clumps: the height follows the row (3000 x 739 at full size)
  EXPECT_GT(a.height, 480 * 0.15);
  EXPECT_LT(a.height, 480 * 0.4);
  EXPECT_GT(foreground_fraction(a), 0.15);
  for (const char* name : {"fig1b_s6_mu0.png", "fig1b_s6_mu0_contacts.png"}) {
    const render::Image b = render::read_png((out / name).string());
    EXPECT_EQ(b.width, 320) << name;
    EXPECT_EQ(b.height, 320) << name;
    EXPECT_GT(foreground_fraction(b), 0.2) << name;
  }
  EXPECT_NE(slurp(out / "fig1b_s6_mu0.png"), slurp(out / "fig1b_s6_mu0_contacts.png"));
  EXPECT_FALSE(fs::exists(out / "fig1c_s6_mu1.png"));

  const auto rows = read_csv(out / "fig1.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("panel"), "a");
  EXPECT_EQ(rows[0].at("image"), "fig1a_shapes.png");
  EXPECT_EQ(std::stol(rows[0].at("bodies")), 5);
  EXPECT_EQ(std::stol(rows[0].at("spheres_given")), spheres_in_clumps());
  EXPECT_NE(rows[0].at("source").find(s6_clump), std::string::npos);
  const long s6_spheres = static_cast<long>(read_clump_file(s6_clump).spheres.size());
  for (int k = 1; k <= 2; ++k) {
    EXPECT_EQ(rows[k].at("panel"), "b");
    EXPECT_EQ(rows[k].at("case"), "s6_low_mu0_seed2");
    EXPECT_EQ(rows[k].at("mu"), "0");
    EXPECT_EQ(rows[k].at("source"), f.final_state.string());
    EXPECT_EQ(std::stol(rows[k].at("bodies")), fixture_bodies);
    EXPECT_EQ(std::stol(rows[k].at("spheres_given")), fixture_bodies * s6_spheres);
    EXPECT_GT(std::stol(rows[k].at("spheres_drawn")), 0);
    EXPECT_EQ(rows[k].at("rendered"), "1");
  }
  EXPECT_EQ(rows[1].at("colour_by"), "orientation");
  EXPECT_EQ(rows[2].at("colour_by"), "contacts");
  EXPECT_EQ(rows[2].at("image"), "fig1b_s6_mu0_contacts.png");

  // --no-plot: the same manifest, nothing rendered
  const fs::path manifest_only = dir / "fig1_no_plot";
  args = {SUPERDEM_FIG1_BINARY, f.results.string(), "-o", manifest_only.string(), "--no-plot"};
  ASSERT_EQ(run(args, log), 0) << slurp(log);
  const auto plain = read_csv(manifest_only / "fig1.csv");
  ASSERT_EQ(plain.size(), 3u);
  EXPECT_EQ(plain[1].at("source"), f.final_state.string());
  EXPECT_EQ(plain[1].at("rendered"), "0");
  EXPECT_EQ(plain[1].at("spheres_drawn"), "");
  for (const auto& e : fs::directory_iterator(manifest_only))
    EXPECT_NE(e.path().extension(), ".png") << e.path();
  if (!std::getenv("SUPERDEM_FIG1_KEEP")) fs::remove_all(dir);  // set it to look at the images
}

TEST(Fig1, WithoutS6PackingsOnlyPanelAIsMade) {
  const fs::path dir = scratch("a_only");
  const Fixture f = make_campaign(dir, false);
  const fs::path out = dir / "fig1";
  const fs::path log = dir / "log.txt";
  std::vector<std::string> args = {SUPERDEM_FIG1_BINARY, f.results.string(), "-o", out.string()};
  args.insert(args.end(), small_images.begin(), small_images.end());
  ASSERT_EQ(run(args, log), 0) << slurp(log);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("panels b, c skipped: no finished s = 6 packing at mu = 0 or mu = 1"),
            std::string::npos)
      << text;
  const render::Image a = render::read_png((out / "fig1a_shapes.png").string());
  EXPECT_EQ(a.width, 480);
  EXPECT_GT(foreground_fraction(a), 0.15);
  std::vector<std::string> pngs;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".png") pngs.push_back(e.path().filename().string());
  EXPECT_EQ(pngs, std::vector<std::string>{"fig1a_shapes.png"});
  const auto rows = read_csv(out / "fig1.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("panel"), "a");
  fs::remove_all(dir);
}

TEST(Fig1, ACampaignWithoutPackingsLeavesAnotherCampaignsPanelsBAndCAlone) {
  // `superdem figures SHEAR_RESULTS -o figures` runs fig1 too: it must not drop the packing
  // campaign's panels b, c from figures/fig1 by remaking panel a alone.
  const fs::path dir = scratch("keep_bc");
  const Fixture f = make_campaign(dir, true);
  const fs::path out = dir / "fig1";
  const fs::path log = dir / "log.txt";
  std::vector<std::string> args = fig1_args(f.results, out);
  ASSERT_EQ(run(args, log), 0) << slurp(log);
  const std::string manifest = slurp(out / "fig1.csv");
  ASSERT_NE(manifest.find("\nb,"), std::string::npos) << manifest;

  const fs::path shear = dir / "shear_results";
  fs::create_directories(shear);
  write_json(shear / "campaign.json",
             {{"format", "superdem-campaign-index"}, {"campaign", "shear_only"}, {"cases", json::array()}});
  args[1] = shear.string();
  EXPECT_EQ(run(args, log), 5) << slurp(log);
  EXPECT_NE(slurp(log).find("holds panels b, c of another campaign"), std::string::npos) << slurp(log);
  EXPECT_EQ(slurp(out / "fig1.csv"), manifest);
  fs::remove_all(dir);
}

TEST(Fig1, ADamagedFinalStateIsRefusedBeforeAnythingIsDrawn) {
  const fs::path dir = scratch("damaged");
  const Fixture f = make_campaign(dir, true);
  {
    const std::string bytes = slurp(f.final_state);
    std::ofstream(f.final_state, std::ios::binary | std::ios::trunc)
        << bytes.substr(0, bytes.size() / 2);
  }
  const fs::path out = dir / "fig1";
  const fs::path log = dir / "log.txt";
  std::vector<std::string> args = {SUPERDEM_FIG1_BINARY, f.results.string(), "-o", out.string()};
  args.insert(args.end(), small_images.begin(), small_images.end());
  EXPECT_EQ(run(args, log), 2) << slurp(log);
  const std::string text = slurp(log);
  EXPECT_NE(text.find(f.final_state.string()), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out / "fig1a_shapes.png"));
  // a missing clumps folder: named, exit 2
  args = {SUPERDEM_FIG1_BINARY, f.results.string(),          "-o", out.string(), "--no-plot",
          "--clumps",           (dir / "no_clumps").string()};
  EXPECT_EQ(run(args, log), 2) << slurp(log);
  EXPECT_NE(slurp(log).find("no_clumps/s2.txt"), std::string::npos) << slurp(log);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace superdem

#endif  // SUPERDEM_FIG1_BINARY
