#include "fidelity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "fig2.hpp"
#include "io/error.hpp"
#include "output.hpp"

namespace superdem::analysis {

namespace {

/// The cost of one run in seconds, and whether it is CPU time (see the header).
std::pair<double, bool> run_cost(const nlohmann::json& performance, const std::string& file) {
  if (performance.is_null()) throw Error(file + ": /performance", "missing");
  const bool cpu = performance.contains("cpu_seconds_last_segment");
  const double seconds =
      number_at(performance, cpu ? "/cpu_seconds_last_segment" : "/wall_seconds_last_segment", file, "/performance");
  const double total = number_at(performance, "/steps_total", file, "/performance");
  const double last = number_at(performance, "/steps_last_segment", file, "/performance");
  return {last > 0.0 ? seconds * total / last : seconds, cpu};
}

/// What is compared by the rule, with the pointer into a FidelityPoint.
struct Quantity {
  const char* name;
  const SeedMean* (*of)(const FidelityPoint&);
};
const Quantity compared[] = {
    {"phi", [](const FidelityPoint& p) { return &p.phi; }},
    {"z", [](const FidelityPoint& p) { return &p.z; }},
    {"face-face", [](const FidelityPoint& p) { return p.face_face ? &*p.face_face : nullptr; }},
};

/// The first of `agrees.size()` rungs, ordered from the cheapest to the reference (the last),
/// from which every richer rung agrees with the reference; the reference itself when the rung
/// just below it does not.
std::size_t first_converged(const std::vector<bool>& agrees) {
  std::size_t first = agrees.size() - 1;
  while (first > 0 && agrees[first - 1]) --first;
  return first;
}

std::string optional_number(const std::optional<SeedMean>& m, double SeedMean::*field) {
  return m ? fmt::format("{:.5f}", (*m).*field) : std::string();
}

}  // namespace

std::vector<FidelityPoint> reduce_fidelity(const CampaignResults& results) {
  std::map<double, std::set<std::string>> fidelities;
  for (const PackingCase& c : results.packings)
    if (!c.fidelity.empty()) fidelities[c.s].insert(c.fidelity);

  struct Values {
    std::vector<double> phi, z, ff, cost, steps;
    std::vector<std::string> cases;
    double spheres_per_body = 0;
    std::string first_file;
    bool all_ff = true, cpu = true;
  };
  std::map<std::tuple<double, std::string, double>, Values> groups;
  for (const PackingCase& c : results.packings) {
    if (fidelities[c.s].size() < minimum_ladder) continue;
    if (c.bodies <= 0 || c.spheres <= 0)
      throw Error(c.result_file + ": /spheres", "missing: the sphere count of the case is needed");
    const double per_body = static_cast<double>(c.spheres) / static_cast<double>(c.bodies);
    Values& v = groups[{c.s, c.fidelity, c.mu}];
    if (v.cases.empty()) {
      v.spheres_per_body = per_body;
      v.first_file = c.result_file;
    } else if (std::abs(v.spheres_per_body - per_body) > 1e-9) {
      throw Error(c.result_file + ": /spheres",
                  fmt::format("{} spheres per body, but {} has {} for the same fidelity {}",
                              per_body, v.first_file, v.spheres_per_body, c.fidelity));
    }
    v.phi.push_back(number_at(c.packing, "/packing_fraction/phi", c.result_file));
    v.z.push_back(number_at(c.packing, "/coordination/z_no_rattlers", c.result_file));
    if (c.packing.contains("contact_topology"))
      v.ff.push_back(number_at(c.packing, "/contact_topology/face_face_body_fraction", c.result_file));
    else
      v.all_ff = false;
    const auto [seconds, cpu] = run_cost(c.performance, c.result_file);
    v.cost.push_back(seconds);
    v.cpu = v.cpu && cpu;
    v.steps.push_back(number_at(c.performance, "/steps_total", c.result_file, "/performance"));
    v.cases.push_back(c.id);
  }
  std::vector<FidelityPoint> out;
  for (const auto& [key, v] : groups) {
    FidelityPoint p;
    std::tie(p.s, p.fidelity, p.mu) = key;
    p.spheres_per_body = v.spheres_per_body;
    p.phi = seed_mean(v.phi);
    p.z = seed_mean(v.z);
    if (v.all_ff) p.face_face = seed_mean(v.ff);
    p.cost_seconds = seed_mean(v.cost);
    p.steps = seed_mean(v.steps);
    p.cost_is_cpu = v.cpu;
    p.cases = v.cases;
    out.push_back(std::move(p));
  }
  std::sort(out.begin(), out.end(), [](const FidelityPoint& a, const FidelityPoint& b) {
    return std::tie(a.s, a.mu, a.spheres_per_body) < std::tie(b.s, b.mu, b.spheres_per_body);
  });
  return out;
}

std::vector<FidelityChoice> fidelity_rule(const std::vector<FidelityPoint>& points) {
  std::map<double, std::vector<const FidelityPoint*>> by_shape;
  for (const FidelityPoint& p : points) by_shape[p.s].push_back(&p);
  std::vector<FidelityChoice> out;
  for (const auto& [s, shape_points] : by_shape) {
    FidelityChoice choice;
    choice.s = s;
    // The rungs in order of spheres per body.
    std::vector<std::pair<std::string, double>> rungs;
    for (const FidelityPoint* p : shape_points)
      if (std::none_of(rungs.begin(), rungs.end(), [&](const auto& r) { return r.first == p->fidelity; }))
        rungs.push_back({p->fidelity, p->spheres_per_body});
    std::sort(rungs.begin(), rungs.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    choice.reference = rungs.back().first;
    choice.reference_spheres = rungs.back().second;
    auto point = [&](const std::string& fidelity, double mu) -> const FidelityPoint* {
      for (const FidelityPoint* p : shape_points)
        if (p->fidelity == fidelity && p->mu == mu) return p;
      return nullptr;
    };
    std::vector<const FidelityPoint*> reference;
    for (const FidelityPoint* p : shape_points)
      if (p->fidelity == choice.reference) reference.push_back(p);
    for (const FidelityPoint* r : reference)
      if (r->phi.n < 2) choice.usable = false;
    auto cost = [&](const std::string& fidelity) {
      double sum = 0.0;
      for (const FidelityPoint* r : reference)
        if (const FidelityPoint* p = point(fidelity, r->mu)) sum += p->cost_seconds.mean;
      return sum;
    };
    std::vector<bool> agrees(rungs.size(), true);
    for (std::size_t k = 0; k + 1 < rungs.size(); ++k) {
      std::string verdict = fmt::format("{} ({} spheres):", rungs[k].first, rungs[k].second);
      bool ok = true;
      for (const FidelityPoint* r : reference) {
        const FidelityPoint* p = point(rungs[k].first, r->mu);
        if (!p) {
          ok = false;
          verdict += fmt::format(" mu = {} not run;", format_number(r->mu));
          continue;
        }
        for (const Quantity& q : compared) {
          const SeedMean* ref = q.of(*r);
          const SeedMean* here = q.of(*p);
          if (!ref || !here) continue;
          const double off = here->mean - ref->mean;
          if (std::abs(off) > ref->sd) {
            ok = false;
            verdict += fmt::format(" mu = {} {} off by {:+.4f} (spread {:.4f});", format_number(r->mu),
                                   q.name, off, ref->sd);
          }
        }
      }
      if (ok) verdict += " within the spread everywhere";
      agrees[k] = ok && choice.usable;
      choice.verdicts.push_back(verdict);
    }
    // The fewest spheres from which every richer rung agrees (a shape has minimum_ladder rungs).
    const std::size_t first = first_converged(agrees);
    if (first + 1 < rungs.size()) {
      choice.chosen = rungs[first].first;
      choice.chosen_spheres = rungs[first].second;
      const double chosen_cost = cost(choice.chosen);
      choice.cost_ratio = chosen_cost > 0.0 ? cost(choice.reference) / chosen_cost : 0.0;
    }
    out.push_back(std::move(choice));
  }
  return out;
}

bool write_fidelity(const CampaignResults& results, const std::string& folder, bool plot) {
  const std::vector<FidelityPoint> points = reduce_fidelity(results);
  if (points.empty()) return false;
  const std::vector<FidelityChoice> rule = fidelity_rule(points);
  make_folder(folder);

  std::string csv =
      "s,fidelity,spheres_per_body,mu,seeds,phi_mean,phi_sem,phi_sd,z_mean,z_sem,z_sd,"
      "face_face_mean,face_face_sem,face_face_sd,cost_seconds_mean,cost_seconds_sem,steps_mean,"
      "cost_kind,cases\n";
  for (const FidelityPoint& p : points) {
    csv += fmt::format("{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.5f},{:.5f},{:.5f},{},{},{},{:.4g},{:.4g},{:.6g},{},{}\n",
                       format_number(p.s), p.fidelity, format_number(p.spheres_per_body),
                       format_number(p.mu), p.phi.n, p.phi.mean, p.phi.sem, p.phi.sd, p.z.mean,
                       p.z.sem, p.z.sd, optional_number(p.face_face, &SeedMean::mean),
                       optional_number(p.face_face, &SeedMean::sem),
                       optional_number(p.face_face, &SeedMean::sd), p.cost_seconds.mean,
                       p.cost_seconds.sem, p.steps.mean, p.cost_is_cpu ? "cpu" : "wall", joined(p.cases, " "));
  }
  write_text(folder, "fidelity_packing.csv", csv);

  std::string rule_csv = "s,reference,reference_spheres,chosen,chosen_spheres,cost_ratio,usable,verdicts\n";
  for (const FidelityChoice& c : rule) {
    rule_csv += fmt::format("{},{},{},{},{},{:.3g},{},\"{}\"\n", format_number(c.s), c.reference,
                            format_number(c.reference_spheres), c.chosen,
                            format_number(c.chosen_spheres), c.cost_ratio, c.usable ? 1 : 0,
                            joined(c.verdicts, " | "));
  }
  write_text(folder, "fidelity_rule.csv", rule_csv);

  // Layout: a column per shape, rows phi, z, face-face fraction, cost; x = spheres per clump.
  std::vector<double> shapes;
  std::set<double> mus;
  double xmin = 1e9, xmax = 0.0;
  for (const FidelityPoint& p : points) {
    if (shapes.empty() || shapes.back() != p.s) shapes.push_back(p.s);
    mus.insert(p.mu);
    xmin = std::min(xmin, p.spheres_per_body);
    xmax = std::max(xmax, p.spheres_per_body);
  }
  const double x0 = xmin / 1.5, x1 = xmax * 1.5;
  struct Row {
    const char* label;
    int column;  // the mean's CSV column; the sem follows
    const Quantity* quantity;
  };
  const Row rows[] = {{"{/Symbol f}", 6, &compared[0]},
                      {"z", 9, &compared[1]},
                      {"face-face", 12, &compared[2]},
                      {"CPU s per packing", 15, nullptr}};
  auto pt_of = [&](double mu) {  // mu = 0 filled circles, then open squares, open triangles ...
    const int types[] = {7, 4, 8, 12, 6};
    const int k = static_cast<int>(std::distance(mus.begin(), mus.find(mu)));
    return types[std::min(k, 4)];
  };
  std::string panels;
  const char letters[] = "abcdefghijklmnop";
  int panel = 0;
  for (const Row& row : rows) {
    const bool last_row = row.quantity == nullptr;
    for (std::size_t c = 0; c < shapes.size(); ++c) {
      const double s = shapes[c];
      std::string clauses;
      // The reference band (mean +- seed sd of the richest rung), per friction.
      if (row.quantity) {
        for (const FidelityChoice& choice : rule) {
          if (choice.s != s) continue;
          for (const FidelityPoint& p : points) {
            if (p.s != s || p.fidelity != choice.reference) continue;
            const SeedMean* m = row.quantity->of(p);
            if (!m) continue;
            clauses += fmt::format(
                "  [{}:{}] '+' using 1:({:.6g}):({:.6g}) with filledcurves lc rgb '{}' fs transparent "
                "solid {} noborder notitle, \\\n",
                x0, x1, m->mean - m->sd, m->mean + m->sd, shape_colour(s), p.mu == *mus.begin() ? 0.18 : 0.10);
          }
        }
      }
      for (double mu : mus) {
        clauses += fmt::format(
            "  'fidelity_packing.csv' skip 1 using (abs($1 - {}) < 1e-9 && abs($4 - {}) < 1e-12 ? $3 : 1/0):{}:{} "
            "with yerrorlines lc rgb '{}' pt {} ps 1.1 dt {} title '{}', \\\n",
            format_number(s), format_number(mu), row.column, row.column + 1, shape_colour(s), pt_of(mu),
            mu == *mus.begin() ? 1 : 2,
            last_row ? fmt::format("{{/Symbol m}} = {}", format_number(mu)) : "");
      }
      clauses.resize(clauses.size() - 4);  // the last ", \\\n"
      panels += fmt::format(
          "  set label 1 '({}) s = {}' at graph 0.96, graph 0.88 right\n"
          "  {}\n  {}\n  {}\n  {}\n  {}\n  plot \\\n{}\n",
          letters[panel], format_number(s), last_row ? "set logscale y" : "unset logscale y",
          last_row ? "set xlabel 'spheres per clump'" : "unset xlabel",
          last_row ? "set format x '%g'" : "set format x ''",
          c == 0 ? fmt::format("set ylabel '{}'", row.label) : "unset ylabel",
          last_row ? "set key top left samplen 1.5 maxrows 2" : "set key off", clauses);
      ++panel;
    }
  }
  const double aspect = 1.9 / std::max<double>(1.0, static_cast<double>(shapes.size()) / 2.0);
  std::string gp = fmt::format(
      "# Speed against accuracy, packings (issue 10; figures/fidelity/README.md): made by\n"
      "# superdem-fidelity from {}; rerun here with `gnuplot fidelity_packing.gp`.\n"
      "# Points: mean over seeds, error bars: standard error; bands: the richest rung's mean +- one\n"
      "# seed standard deviation (the rule's tolerance, fidelity_rule.csv).\n"
      "set datafile separator ','\n"
      "set logscale x\n"
      "set xrange [{}:{}]\n"
      "set xtics (1, 3, 10, 30, 100, 300)\n"
      "set offsets 0, 0, graph 0.08, graph 0.08\n"
      "do for [t in 'png svg'] {{\n"
      "  if (t eq 'png') {{\n    {}  }} else {{\n    {}  }}\n"
      "  set multiplot layout {},{} margins 0.17,0.98,0.07,0.99 spacing 0.08,0.012\n"
      "{}"
      "  unset multiplot\n"
      "}}\n",
      results.folder, x0, x1, png_terminal(aspect, "fidelity_packing.png"),
      svg_terminal(aspect, "fidelity_packing.svg"), std::size(rows), shapes.size(), panels);
  write_text(folder, "fidelity_packing.gp", gp);
  if (plot) run_gnuplot(folder, "fidelity_packing.gp");
  return true;
}

std::vector<FlowFidelityPoint> reduce_flow_fidelity(const ShearResults& results) {
  struct Values {
    std::vector<double> mu, inertial, cost;
    std::vector<std::string> cases;
  };
  // Keys: (s, mu, v_upp) then (dt / t_c, spheres per body); dt is rounded to 1e-9 relative so
  // that one step size read back from two files is one key.
  using Outer = std::tuple<double, double, double>;
  std::map<Outer, std::map<std::pair<double, double>, Values>> groups;
  for (const ShearCase& c : results.cases) {
    if (c.bodies <= 0 || c.spheres <= 0)
      throw Error(c.result_file + ": /spheres", "missing: the sphere count of the case is needed");
    if (!(c.dt_over_contact_time > 0.0))
      throw Error(c.result_file + ": /case/dt", "missing: dt and contact_time of the resolved case are needed");
    const double dt = std::round(c.dt_over_contact_time * 1e9) / 1e9;
    Values& v = groups[{c.s, c.mu, c.v_upp}][{dt, static_cast<double>(c.spheres) / static_cast<double>(c.bodies)}];
    v.mu.push_back(c.mu_tilde);
    v.inertial.push_back(c.inertial_number);
    v.cost.push_back(run_cost(c.performance, c.result_file).first);
    v.cases.push_back(c.id);
  }
  std::vector<FlowFidelityPoint> out;
  for (const auto& [outer, inner] : groups) {
    if (inner.size() < 2) continue;
    for (const auto& [key, v] : inner) {
      FlowFidelityPoint p;
      std::tie(p.s, p.mu, p.v_upp) = outer;
      std::tie(p.dt_over_contact_time, p.spheres_per_body) = key;
      p.mu_tilde = seed_mean(v.mu);
      p.inertial_number = seed_mean(v.inertial);
      p.cost_seconds = seed_mean(v.cost);
      p.cases = v.cases;
      out.push_back(std::move(p));
    }
  }
  return out;
}

std::vector<FlowChoice> flow_fidelity_rule(const std::vector<FlowFidelityPoint>& points) {
  std::map<std::tuple<double, double, double>, std::vector<const FlowFidelityPoint*>> groups;
  for (const FlowFidelityPoint& p : points) groups[{p.s, p.mu, p.v_upp}].push_back(&p);
  std::vector<FlowChoice> out;
  for (const auto& [key, group] : groups) {
    for (const bool over_fidelity : {true, false}) {
      // The line through the group: fixed dt (over fidelity) or fixed fidelity (over dt), the
      // one with the most points.
      std::map<double, std::vector<const FlowFidelityPoint*>> lines;
      for (const FlowFidelityPoint* p : group)
        lines[over_fidelity ? p->dt_over_contact_time : p->spheres_per_body].push_back(p);
      std::vector<const FlowFidelityPoint*> line;
      for (const auto& [fixed, members] : lines)
        if (members.size() > line.size()) line = members;
      if (line.size() < 2) continue;
      auto x = [&](const FlowFidelityPoint* p) { return over_fidelity ? p->spheres_per_body : p->dt_over_contact_time; };
      // Ordered from the cheapest to the reference: fewest spheres first, or largest dt first.
      std::sort(line.begin(), line.end(), [&](auto* a, auto* b) { return over_fidelity ? x(a) < x(b) : x(a) > x(b); });
      FlowChoice c;
      std::tie(c.s, c.mu, c.v_upp) = key;
      c.over = over_fidelity ? "fidelity" : "dt";
      const FlowFidelityPoint* ref = line.back();
      c.reference = x(ref);
      c.usable = ref->mu_tilde.n >= 2;
      std::vector<bool> agrees(line.size(), true);
      for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        const double off = line[k]->mu_tilde.mean - ref->mu_tilde.mean;
        agrees[k] = c.usable && std::abs(off) <= ref->mu_tilde.sd;
        c.verdicts.push_back(fmt::format("{} {}: mu~ off by {:+.4f} (spread {:.4f}){}", c.over, format_number(x(line[k])),
                                         off, ref->mu_tilde.sd, agrees[k] ? ", within" : ""));
      }
      const std::size_t first = first_converged(agrees);
      if (first + 1 < line.size()) {
        c.chosen = x(line[first]);
        c.cost_ratio = ref->cost_seconds.mean / line[first]->cost_seconds.mean;
      }
      out.push_back(std::move(c));
    }
  }
  return out;
}

bool write_flow_fidelity(const ShearResults& results, const std::string& folder, bool plot) {
  const std::vector<FlowFidelityPoint> points = reduce_flow_fidelity(results);
  if (points.empty()) return false;
  const std::vector<FlowChoice> rule = flow_fidelity_rule(points);
  make_folder(folder);
  std::string csv =
      "s,mu,v_upp,dt_over_contact_time,spheres_per_body,seeds,mu_tilde_mean,mu_tilde_sem,mu_tilde_sd,"
      "inertial_number_mean,inertial_number_sem,cost_seconds_mean,cost_seconds_sem,cases\n";
  for (const FlowFidelityPoint& p : points) {
    csv += fmt::format("{},{},{},{},{},{},{:.5f},{:.5f},{:.5f},{:.5g},{:.3g},{:.4g},{:.4g},{}\n", format_number(p.s),
                       format_number(p.mu), format_number(p.v_upp), format_number(p.dt_over_contact_time),
                       format_number(p.spheres_per_body), p.mu_tilde.n, p.mu_tilde.mean, p.mu_tilde.sem,
                       p.mu_tilde.sd, p.inertial_number.mean, p.inertial_number.sem, p.cost_seconds.mean,
                       p.cost_seconds.sem, joined(p.cases, " "));
  }
  write_text(folder, "fidelity_flow.csv", csv);
  std::string rule_csv = "s,mu,v_upp,over,reference,chosen,cost_ratio,usable,verdicts\n";
  for (const FlowChoice& c : rule) {
    rule_csv += fmt::format("{},{},{},{},{},{},{:.3g},{},\"{}\"\n", format_number(c.s), format_number(c.mu),
                            format_number(c.v_upp), c.over, format_number(c.reference), format_number(c.chosen),
                            c.cost_ratio, c.usable ? 1 : 0, joined(c.verdicts, " | "));
  }
  write_text(folder, "fidelity_flow_rule.csv", rule_csv);

  // Two panels: mu~ against spheres per clump at the fidelity line's dt, and against dt / t_c
  // at the dt line's fidelity; the cost of a run on the right-hand axis of each. The CSV holds
  // both lines' rows (the reference run is on both), so each panel's points go into the script
  // as a datablock of their own, sorted by x: a line drawn from the CSV with the other rows
  // filtered out (1/0) breaks at each of them, even with `smooth unique`.
  std::string panels, datablocks;
  const char* letters = "ab";
  int panel = 0;
  for (const FlowChoice& c : rule) {
    if (panel >= 2) break;
    const bool over_fidelity = c.over == "fidelity";
    // the fixed coordinate of this line: that of the reference point
    double fixed = 0.0;
    for (const FlowFidelityPoint& p : points)
      if (p.s == c.s && p.mu == c.mu && p.v_upp == c.v_upp &&
          (over_fidelity ? p.spheres_per_body : p.dt_over_contact_time) == c.reference)
        fixed = over_fidelity ? p.dt_over_contact_time : p.spheres_per_body;
    const FlowFidelityPoint* ref = nullptr;
    for (const FlowFidelityPoint& p : points)
      if (p.s == c.s && p.mu == c.mu && p.v_upp == c.v_upp && p.spheres_per_body == (over_fidelity ? c.reference : fixed) &&
          p.dt_over_contact_time == (over_fidelity ? fixed : c.reference))
        ref = &p;
    double lo = 1e300, hi = 0.0;
    for (const FlowFidelityPoint& p : points)
      if (p.s == c.s && p.mu == c.mu && p.v_upp == c.v_upp) {
        const double x = over_fidelity ? p.spheres_per_body : p.dt_over_contact_time;
        lo = std::min(lo, x / 1.5);
        hi = std::max(hi, x * 1.5);
      }
    std::vector<std::array<double, 4>> rows;  // x, mu~, its standard error, cost
    for (const FlowFidelityPoint& p : points)
      if (p.s == c.s && p.mu == c.mu && p.v_upp == c.v_upp &&
          (over_fidelity ? p.dt_over_contact_time : p.spheres_per_body) == fixed)
        rows.push_back({over_fidelity ? p.spheres_per_body : p.dt_over_contact_time, p.mu_tilde.mean, p.mu_tilde.sem,
                        p.cost_seconds.mean});
    std::sort(rows.begin(), rows.end());
    const std::string block = fmt::format("$panel_{}", letters[panel]);
    datablocks += block + " << EOD\n# x, mu~, standard error, CPU s per run\n";
    for (const auto& r : rows) datablocks += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g}\n", r[0], r[1], r[2], r[3]);
    datablocks += "EOD\n";
    panels += fmt::format(
        "  set label 1 '({}) s = {}, {{/Symbol m}} = {}, I = {:.2g}' at graph 0.04, graph 0.92\n"
        "  set xlabel '{}'\n"
        "  set xrange [{:.6g}:{:.6g}]\n  set offsets 0, 0, graph 0.1, graph 0.1\n"
        "  plot '+' using 1:({:.6g}):({:.6g}) with filledcurves lc rgb '{}' fs transparent solid 0.18 noborder "
        "notitle, \\\n"
        "    {} using 1:2:3 with yerrorlines lc rgb '{}' pt 13 ps 1.2 title 'μ̃', \\\n"
        "    {} using 1:4 axes x1y2 with linespoints lc rgb '#666666' pt 6 dt 2 title 'CPU s per run'\n",
        letters[panel], format_number(c.s), format_number(c.mu), ref ? ref->inertial_number.mean : 0.0,
        over_fidelity ? fmt::format("spheres per clump (dt = {} t_c)", format_number(fixed))
                      : fmt::format("dt / t_c ({} spheres per clump)", format_number(fixed)),
        lo, hi, ref ? ref->mu_tilde.mean - ref->mu_tilde.sd : 0.0, ref ? ref->mu_tilde.mean + ref->mu_tilde.sd : 0.0,
        shape_colour(c.s), block, shape_colour(c.s), block);
    ++panel;
  }
  std::string gp = fmt::format(
      "# Speed against accuracy, flow (issue 10; figures/fidelity/README.md): made by superdem-fidelity\n"
      "# from {}; rerun here with `gnuplot fidelity_flow.gp`. Points: mean over seeds, error bars:\n"
      "# standard error; band: the reference's mean +- one seed standard deviation (the rule's tolerance).\n"
      "set datafile separator ','\n"
      "{}"
      "set logscale x\n"
      "set logscale y2\n"
      "set ytics nomirror\n"
      "set y2tics\n"
      "set ylabel 'μ̃'\n"
      "set y2label 'CPU s per run'\n"
      "set key bottom right samplen 1.5\n"
      "do for [t in 'png svg'] {{\n"
      "  if (t eq 'png') {{\n    {}  }} else {{\n    {}  }}\n"
      "  set multiplot layout {},1 margins 0.17,0.79,0.12,0.98 spacing 0,0.12\n"
      "{}"
      "  unset multiplot\n"
      "}}\n",
      results.folder, datablocks, png_terminal(0.6 * panel + 0.15, "fidelity_flow.png"),
      svg_terminal(0.6 * panel + 0.15, "fidelity_flow.svg"), panel, panels);
  write_text(folder, "fidelity_flow.gp", gp);
  if (plot) run_gnuplot(folder, "fidelity_flow.gp");
  return true;
}

}  // namespace superdem::analysis
