#include "fig45_shear.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <set>
#include <tuple>

#include "figure_main.hpp"
#include "stats.hpp"
#include "io/error.hpp"

namespace superdem::analysis {

using nlohmann::json;

namespace {

/// The one s of every shape of the case (a bidisperse cell has two sizes of one shape).
double shear_case_s(const json& result, const json& parameters, const std::string& file) {
  if (!result.contains("case") || !result["case"].is_object() || !result["case"].contains("shapes") ||
      !result["case"]["shapes"].is_array() || result["case"]["shapes"].empty())
    throw Error(file + ": /case/shapes", "missing or empty (the resolved case must be there)");
  const json& shapes = result["case"]["shapes"];
  std::optional<double> s;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const std::string prefix = "/case/shapes/" + std::to_string(k);
    std::optional<double> here;
    if (shapes[k].is_object() && shapes[k].contains("sphere")) here = 2.0;
    if (shapes[k].is_object() && shapes[k].contains("s")) here = number_at(shapes[k], "/s", file, prefix);
    if (!here) {
      if (parameters.contains("s")) continue;  // the index names it (checked below)
      throw Error(file + ": " + prefix + "/s", "the shape states no s and the campaign index gives none");
    }
    if (s && std::abs(*s - *here) > 1e-12)
      throw Error(file + ": " + prefix + "/s",
                  fmt::format("s = {} differs from shape 0's s = {}: Figs. 4 and 5 need one shape per case", *here, *s));
    s = here;
  }
  if (parameters.contains("s")) {
    if (!parameters["s"].is_number()) throw Error(file, "the campaign index's parameter s is not a number");
    const double p = parameters["s"].get<double>();
    if (s && std::abs(*s - p) > 1e-12)
      throw Error(file + ": /case/shapes", fmt::format("s = {} differs from the campaign index's s = {}", *s, p));
    s = p;
  }
  return *s;
}

bool bool_at(const json& j, const json::json_pointer& p, const std::string& file, const std::string& pointer) {
  if (!j.contains(p)) throw Error(file + ": " + pointer, "missing");
  if (!j.at(p).is_boolean()) throw Error(file + ": " + pointer, "is not true or false");
  return j.at(p).get<bool>();
}

ShearCase read_shear_case(const IndexedCase& entry, const json& result, RateChoice rate) {
  const std::string& file = entry.result_file;
  const json& shear = result["shear"];
  if (!shear.is_object()) throw Error(file + ": /shear", "is not an object");
  ShearCase c;
  c.id = entry.id;
  c.result_file = file;
  c.mu = number_at(result, "/case/contact/mu", file, "");
  c.seed = static_cast<long>(number_at(result, "/case/seed", file, ""));
  c.s = shear_case_s(result, entry.parameters, file);
  const json& parameters = entry.parameters;
  if (parameters.contains("mu") &&
      !(parameters["mu"].is_number() && std::abs(parameters["mu"].get<double>() - c.mu) < 1e-15))
    throw Error(file + ": /case/contact/mu",
                fmt::format("mu = {} differs from the campaign index's {}", c.mu, parameters["mu"].dump()));
  if (parameters.contains("fidelity")) {
    if (!parameters["fidelity"].is_string()) throw Error(file, "the campaign index's parameter fidelity is not a string");
    c.fidelity = parameters["fidelity"].get<std::string>();
  }
  const std::string prefix = "/shear";
  c.v_upp = number_at(shear, "/settings/v_upp", file, prefix);
  c.pressure = number_at(shear, "/settings/pressure", file, prefix);
  c.gap = number_at(shear, "/gap/mean", file, prefix);
  c.inertial_number_bulk = number_at(shear, "/inertial_number/bulk/mean", file, prefix);
  c.inertial_number_nominal = number_at(shear, "/inertial_number/nominal", file, prefix);
  if (rate == RateChoice::bulk) {
    c.inertial_number = c.inertial_number_bulk;
    c.inertial_number_error = number_at(shear, "/inertial_number/bulk/error", file, prefix);
  } else {
    c.inertial_number = c.inertial_number_nominal;
    c.inertial_number_error = 0.0;  // v_upp is set; the gap's spread is far below the points' size
  }
  c.mu_tilde = number_at(shear, "/mu/mean", file, prefix);
  c.mu_tilde_error = number_at(shear, "/mu/error", file, prefix);
  c.mu_tilde_bulk = number_at(shear, "/bulk/mu/mean", file, prefix);
  c.mu_tilde_bulk_error = number_at(shear, "/bulk/mu/error", file, prefix);
  c.steady = bool_at(shear, json::json_pointer("/steady_state/detected"), file, "/shear/steady_state/detected");
  if (result.contains("bodies")) c.bodies = static_cast<long>(number_at(result, "/bodies", file, ""));
  if (result.contains("spheres")) c.spheres = static_cast<long>(number_at(result, "/spheres", file, ""));
  if (result["case"].contains("dt") && result["case"].contains("contact_time"))
    c.dt_over_contact_time = number_at(result, "/case/dt", file, "") / number_at(result, "/case/contact_time", file, "");
  if (result.contains("performance")) c.performance = result["performance"];
  // Values a fit cannot use are damage, not data (a finished run always has them).
  if (!(c.inertial_number > 0.0))
    throw Error(file + ": /shear/inertial_number", fmt::format("I = {} is not positive", c.inertial_number));
  if (!(c.mu_tilde_error > 0.0))
    throw Error(file + ": /shear/mu/error",
                fmt::format("{} is not positive (a block error of a finished run is)", c.mu_tilde_error));
  if (!(c.mu_tilde > 0.0)) throw Error(file + ": /shear/mu/mean", fmt::format("mu~ = {} is not positive", c.mu_tilde));
  if (c.inertial_number_error < 0.0 || c.mu_tilde_bulk_error < 0.0)
    throw Error(file + ": /shear", "an error is negative");
  return c;
}

std::tuple<double, int, std::string> series_key(double s, const std::string& fidelity) {
  return {s, fidelity == "star" ? 1 : 0, fidelity};
}

std::string optional_number(bool present, double x, const char* format = "{:.6g}") {
  return present ? fmt::format(fmt::runtime(format), x) : "";
}

}  // namespace

ShearResults read_shear_results(const std::string& folder, RateChoice rate) {
  const CampaignIndex index = read_campaign_index(folder);
  ShearResults out;
  out.folder = index.folder;
  out.name = index.name;
  for (const IndexedCase& entry : index.cases) {
    if (!entry.finished) {
      out.unfinished.push_back({entry.id, "not finished (no result.json)"});
      continue;
    }
    const json result = read_json_file(entry.result_file);
    if (!result.is_object()) throw Error(entry.result_file, "is not a JSON object");
    const bool says_shear = result.contains("protocol") && result["protocol"] == "shear";
    if (!result.contains("shear")) {
      if (says_shear) throw Error(entry.result_file + ": /shear", "missing in a shear run's result");
      ++out.other_cases;
      continue;
    }
    out.cases.push_back(read_shear_case(entry, result, rate));
  }
  return out;
}

ShearResults read_shear_results(const std::vector<std::string>& folders, RateChoice rate) {
  return read_merged<ShearResults>(
      folders, [rate](const std::string& f) { return read_shear_results(f, rate); },
      [](ShearResults& out, ShearResults& part, const std::string& prefix) {
        for (ShearCase& c : part.cases) {
          c.id = prefix + c.id;
          out.cases.push_back(std::move(c));
        }
        for (SkippedCase& c : part.unfinished) out.unfinished.push_back({prefix + c.id, c.reason});
        out.other_cases += part.other_cases;
      });
}

std::string rule_name(Mu0Rule rule) { return rule == Mu0Rule::no_curvature ? "no_curvature" : "linear_intercept"; }

std::vector<RheologyGroup> fit_groups(const ShearResults& results, const superdem::RheologyOptions& options) {
  std::map<std::tuple<double, int, std::string, double>, std::vector<const ShearCase*>> groups;
  std::map<double, std::set<std::string>> fidelities;  // per s, the non-star fidelities
  for (const ShearCase& c : results.cases) {
    const auto [s, star, fid] = series_key(c.s, c.fidelity);
    groups[{s, star, fid, c.mu}].push_back(&c);
    if (c.fidelity != "star") fidelities[c.s].insert(c.fidelity);
  }
  std::vector<RheologyGroup> out;
  for (auto& [key, points] : groups) {
    const auto& [s, star, fid, mu] = key;
    RheologyGroup g;
    g.series = static_cast<int>(out.size());
    g.s = s;
    g.fidelity = fid;
    g.mu = mu;
    g.shape_label = shape_label(s, fid, fidelities[s].size() > 1);
    g.label = g.shape_label + "; mu = " + format_number(mu);  // no comma: a CSV field
    std::sort(points.begin(), points.end(), [](const ShearCase* a, const ShearCase* b) {
      return std::tie(a->inertial_number, a->seed, a->id) < std::tie(b->inertial_number, b->seed, b->id);
    });
    g.points = points;
    // The study's two rules (PHYSICS.md §6): frictionless data have no linear regime at small I.
    g.rule = mu == 0.0 ? Mu0Rule::no_curvature : Mu0Rule::linear_intercept;
    // One point per upper-wall speed: the seeds at one speed are one rate measured again, and
    // in a 187-body cell they differ by more than a run's block error (a seed's packing keeps
    // its own structure), so the mean with the seeds' own scatter is the measurement.
    std::map<double, std::vector<const ShearCase*>> by_rate;
    for (const ShearCase* c : points) by_rate[c->v_upp].push_back(c);
    for (const auto& [v_upp, cases] : by_rate) {
      std::vector<double> i, m;
      double block = 0.0;
      for (const ShearCase* c : cases) {
        i.push_back(c->inertial_number), m.push_back(c->mu_tilde);
        block += c->mu_tilde_error * c->mu_tilde_error;
      }
      const SeedMean mu = seed_mean(m);
      const double error = std::max(std::sqrt(block) / mu.n, mu.sem);  // sem is 0 for one case
      g.rates.push_back({v_upp, mu.n, {seed_mean(i).mean, mu.mean, error}});
    }
    std::sort(g.rates.begin(), g.rates.end(),
              [](const RateMean& a, const RateMean& b) { return a.point.inertial_number < b.point.inertial_number; });
    std::vector<RheologyPoint> data;
    for (const RateMean& r : g.rates) data.push_back(r.point);
    superdem::RheologyOptions fit = options;
    if (fit.small_points == 0) fit.small_points = std::max<int>(4, static_cast<int>(data.size()));  // every point
    try {
      g.fit = fit_rheology(data, g.rule, fit);
    } catch (const Error& e) {
      // Too few points or no convergence: the group is drawn without its fit (header comment).
      g.no_fit_reason = e.what();
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::string fit_points_csv(const std::vector<RheologyGroup>& groups) {
  std::string csv = "series,label,v_upp,cases,I,mu_tilde,mu_tilde_err\n";
  for (const RheologyGroup& g : groups)
    for (const RateMean& r : g.rates)
      csv += fmt::format("{},{},{},{},{},{},{}\n", g.series, g.label, format_number(r.v_upp), r.cases,
                         format_number(r.point.inertial_number), format_number(r.point.mu),
                         format_number(r.point.mu_error));
  return csv;
}

std::string fits_csv(const std::vector<RheologyGroup>& groups) {
  std::string csv =
      "series,label,s,fidelity,mu,mu_plot,points,I_min,I_max,rule,mu0,mu0_err,d,d_err,alpha,alpha_err,chi2,"
      "intercept_vs_lowest_mu,free_mu0,free_mu0_err,free_d,free_d_err,free_alpha,free_alpha_err,free_converged,"
      "no_fit_reason,slope,slope_err,error_scale,rates\n";
  for (const RheologyGroup& g : groups) {
    const bool f = g.fit.has_value();
    const RheologyFit fit = f ? *g.fit : RheologyFit{};
    const bool linear = g.rule == Mu0Rule::linear_intercept;
    std::string reason = g.no_fit_reason;
    std::replace(reason.begin(), reason.end(), ',', ';');  // one CSV field
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", g.series,
                       g.label, format_number(g.s), g.fidelity, format_number(g.mu),
                       format_number(g.mu > 0.0 ? g.mu : 5e-4), g.points.size(),
                       format_number(g.points.front()->inertial_number), format_number(g.points.back()->inertial_number),
                       rule_name(g.rule), optional_number(f, fit.mu0, "{:.10g}"), optional_number(f, fit.mu0_error),
                       optional_number(f, fit.d, "{:.10g}"), optional_number(f, fit.d_error),
                       optional_number(f, fit.alpha, "{:.10g}"), optional_number(f, fit.alpha_error),
                       optional_number(f, fit.chi2), optional_number(f && linear, fit.intercept_vs_lowest),
                       optional_number(f && fit.free_converged, fit.free_mu0),
                       optional_number(f && fit.free_converged, fit.free_mu0_error),
                       optional_number(f && fit.free_converged, fit.free_d),
                       optional_number(f && fit.free_converged, fit.free_d_error),
                       optional_number(f && fit.free_converged, fit.free_alpha),
                       optional_number(f && fit.free_converged, fit.free_alpha_error),
                       f ? (fit.free_converged ? "1" : "0") : "", reason, optional_number(f && linear, fit.slope),
                       optional_number(f && linear, fit.slope_error), optional_number(f, fit.error_scale),
                       g.rates.size());
  }
  return csv;
}

int shape_point(double s) {
  const double known[] = {2.0, 2.5, 3.0, 4.5, 6.0};
  const int pt[] = {7, 5, 9, 11, 13};
  for (int k = 0; k < 5; ++k)
    if (std::abs(s - known[k]) < 1e-9) return pt[k];
  return 15;
}

int shear_figure_main(int argc, char** argv, const std::string& figure, const std::string& description,
                      const ShearFigureWriter& write) {
  ShearFigureOptions options;
  std::string rate = "bulk";
  auto add_options = [&](void* p) {
    CLI::App& app = *static_cast<CLI::App*>(p);
    app.add_option("--rate", rate, "the shear rate of I: bulk (measured away from the walls) or nominal (v_upp/gap)")
        ->check(CLI::IsMember({"bulk", "nominal"}))
        ->capture_default_str();
    options.fit.small_points = 0;  // every point of a group (figures/README.md, Fig. 4)
    app.add_option("--small-points", options.fit.small_points,
                   "mu = 0: the points at smallest I whose log-log curvature mu~0 removes (at least 4; 0: all)")
        ->check(CLI::IsMember({0}) | CLI::Range(4, 1000))
        ->capture_default_str();
  };
  return figure_command(argc, argv, figure, description, add_options,
                        [&](const std::string& program, const std::vector<std::string>& results_folders,
                            const std::string& out, bool plot) {
    options.rate = rate == "nominal" ? RateChoice::nominal : RateChoice::bulk;
    const ShearResults results = read_shear_results(results_folders, options.rate);
    if (results.cases.empty()) {
      fmt::print(stderr, "{}: no data: no finished shear case in {} ({} other finished, {} unfinished)\n", program,
                 joined(results_folders, " + "), results.other_cases, results.unfinished.size());
      return exit_no_data;
    }
    for (const SkippedCase& s : results.unfinished) fmt::print("{}: skipped case {}: {}\n", program, s.id, s.reason);
    for (const ShearCase& c : results.cases)
      if (!c.steady)
        fmt::print("{}: case {}: steady state not detected (averaged after max_transient_strain); kept\n", program,
                   c.id);
    const std::vector<RheologyGroup> groups = fit_groups(results, options.fit);
    for (const RheologyGroup& g : groups)
      if (!g.fit) fmt::print("{}: {}: no fit: {}\n", program, g.label, g.no_fit_reason);
    write(results, groups, out, plot);
    fmt::print("{}: {} shear cases in {} groups of campaign {} -> {}/\n", program, results.cases.size(), groups.size(),
               results.name, out);
    return 0;
  });
}

}  // namespace superdem::analysis
