// superdem clump: build a superball clump (or check an existing one), report it against the
// ideal shape and write it as text, JSON or a LAMMPS molecule file.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "cli/commands.hpp"
#include "geometry/clump_builder.hpp"
#include "geometry/clump_io.hpp"
#include "io/shape_file.hpp"
#include "geometry/clump_report.hpp"
#include "io/error.hpp"

namespace superdem {

namespace {

void print_report(std::FILE* out, const ClumpReport& r, std::optional<double> seconds) {
  fmt::print(out,
             "superball s = {}, a = {}: {} spheres, radii {:.4f} to {:.4f}, cube-symmetric: {}\n",
             r.s, r.a, r.n_spheres, r.r_min, r.r_max, r.symmetric ? "yes" : "no");
  fmt::print(out, "  fill (union / V(s)) = {:.6f} +- {:.1e};  V(s) = {:.10g}, union = {:.10g}\n",
             r.fill, r.fill_error, r.ideal_volume, r.union_props.volume);
  fmt::print(out, "  surface error: rms {:.5f} a, max {:.5f} a ({} samples)\n", r.surface_rms,
             r.surface_max, r.surface_samples);
  fmt::print(out, "  spheres that can touch another body: {} (buried {})\n", r.exposed.size(),
             r.n_buried);
  const Mat3& I = r.union_props.inertia;
  fmt::print(out, "  principal moment: ideal {:.10g}; union diag {:.10g} {:.10g} {:.10g}\n",
             r.ideal_moment, I(0, 0), I(1, 1), I(2, 2));
  if (seconds) fmt::print(out, "  build time {:.2f} s\n", *seconds);
  for (const Protrusion& p : r.outside) {
    fmt::print(out, "  OUTSIDE: sphere {} reaches {:.3e} a beyond the surface\n", p.index,
               p.excess);
  }
}

std::string format_of(const std::string& format, const std::string& output) {
  if (!format.empty()) return format;
  const std::string ext = std::filesystem::path(output).extension().string();
  if (ext == ".json") return "json";
  if (ext == ".mol") return "lammps";
  return "txt";
}

double metadata_number(const ClumpFile& clump, const std::string& key, const std::string& where) {
  const auto it = clump.metadata.find(key);
  if (it == clump.metadata.end())
    throw Error(where, "no `# " + key + " = ...` line; give it on the command line");
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    throw Error(where, "`# " + key + "` is not a number");
  }
}

}  // namespace

int clump_command(int argc, char** argv) {
  CLI::App app{"Build, report and export a superball clump (or check one with --check)",
               "superdem clump"};
  double s = 0.0, a = 1.0, fill = 0.0;
  int spheres = 0;
  std::string output, format, check, variant = "centred";
  bool no_symmetry = false;
  std::vector<double> offset;
  app.add_option("--s", s, "superball exponent, >= 2");
  auto* fill_option =
      app.add_option("--fill", fill, "target union fill of V(s), in (0, 1]: fewest spheres");
  auto* count_option =
      app.add_option("--spheres", spheres, "at most this many spheres: largest fill");
  fill_option->excludes(count_option);
  app.add_option("--size", a, "half-width a (default 1)");
  app.add_option("-o,--output", output,
                 "output file (format from its extension), or a stem with --format all");
  app.add_option("--format", format, "txt, json, lammps, or all (stem.txt, stem.json, stem.mol)")
      ->check(CLI::IsMember({"txt", "json", "lammps", "all"}));
  app.add_flag("--no-symmetry", no_symmetry, "greedy over single spheres, no cube symmetry");
  app.add_option("--variant", variant,
                 "centred, or offcentre (first sphere off the centre: the study's 2*)")
      ->check(CLI::IsMember({"centred", "offcentre"}));
  app.add_option("--offset", offset, "off-centre variant: the first sphere's centre x y z, in a")
      ->expected(3);
  app.add_option("--check", check, "validate an existing clump text file instead of building");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    throw Error("clump", e.what());
  }

  if (!check.empty()) {
    const ClumpFile clump = read_clump_file(check);
    if (app.count("--s") == 0) s = metadata_number(clump, "s", check);
    if (app.count("--size") == 0 && clump.metadata.count("a"))
      a = metadata_number(clump, "a", check);
    if (!(s >= 2.0)) throw Error("--s", "the exponent s must be >= 2");
    if (!(a > 0.0)) throw Error("--size", "the half-width a must be > 0");
    const ClumpReport report = analyse_clump(clump.spheres, s, a);
    print_report(stdout, report, std::nullopt);
    fmt::print("{}: {} of {} spheres outside the superball\n", check, report.outside.size(),
               report.n_spheres);
    return report.outside.empty() ? 0 : 1;
  }

  if (app.count("--s") == 0) throw Error("--s", "the superball exponent is required");
  ClumpOptions options;
  options.s = s;
  options.a = a;
  options.target_fill = fill;
  options.max_spheres = spheres;
  options.symmetric = !no_symmetry;
  options.variant = variant == "offcentre" ? ClumpVariant::offcentre : ClumpVariant::centred;
  if (!offset.empty()) options.offset = Vec3(offset[0], offset[1], offset[2]);
  if (app.count("--fill") == 0 && app.count("--spheres") == 0) {
    throw Error("--fill", "give one of --fill F and --spheres N");
  }
  validate(options);
  const std::string kind = format_of(format, output);
  if (kind == "all" && output.empty()) throw Error("--format", "`all` needs -o STEM");

  // The command that regenerates this clump (canonical, without the output options).
  std::string command = fmt::format("superdem clump --s {}", s);
  if (app.count("--size")) command += fmt::format(" --size {}", a);
  command +=
      app.count("--fill") ? fmt::format(" --fill {}", fill) : fmt::format(" --spheres {}", spheres);
  if (no_symmetry) command += " --no-symmetry";
  if (options.variant == ClumpVariant::offcentre) {
    command += fmt::format(" --variant offcentre");
    if (!offset.empty())
      command += fmt::format(" --offset {} {} {}", offset[0], offset[1], offset[2]);
  }

  const auto start = std::chrono::steady_clock::now();
  const BuiltClump built = build_clump(options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const ClumpReport report = analyse_clump(built.spheres, s, a);

  if (output.empty()) {
    fmt::print("{}", clump_text(built.spheres, report, command));
    print_report(stderr, report, seconds);
    return 0;
  }
  if (kind == "txt" || kind == "all") {
    write_file(kind == "all" ? output + ".txt" : output,
               clump_text(built.spheres, report, command));
  }
  if (kind == "json" || kind == "all") {
    write_file(kind == "all" ? output + ".json" : output,
               clump_json(built.spheres, report, command));
  }
  if (kind == "lammps" || kind == "all") {
    write_file(kind == "all" ? output + ".mol" : output,
               clump_lammps(built.spheres, report, command));
  }
  print_report(stdout, report, seconds);
  return 0;
}

}  // namespace superdem
