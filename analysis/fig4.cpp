#include "fig4.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "fig2.hpp"
#include "io/error.hpp"
#include "output.hpp"

namespace superdem::analysis {

namespace {

/// Dash type of a friction value: its rank among the campaign's frictions (gnuplot dt 1, 2, ...).
std::map<double, int> friction_dashes(const std::vector<RheologyGroup>& groups) {
  std::set<double> mus;
  for (const RheologyGroup& g : groups) mus.insert(g.mu);
  std::map<double, int> out;
  for (double mu : mus) out[mu] = static_cast<int>(out.size()) + 1;
  return out;
}

/// Filled gnuplot point type of a friction value by its rank (circle, square, triangle, diamond,
/// inverted triangle, pentagon); the open one is one less.
std::map<double, int> friction_points(const std::vector<RheologyGroup>& groups) {
  const int pt[] = {7, 5, 9, 13, 11, 15};
  std::map<double, int> out;
  for (const auto& [mu, rank] : friction_dashes(groups)) out[mu] = pt[(rank - 1) % 6];
  return out;
}

/// The study's Fig. 4 draws s = 2, 3 and 6 (PHYSICS.md 7.4): those of the groups when any are
/// there, else every shape (a campaign of other shapes still gets its figure). The CSVs keep all.
std::vector<const RheologyGroup*> drawn_groups(const std::vector<RheologyGroup>& groups) {
  std::vector<const RheologyGroup*> study, all;
  for (const RheologyGroup& g : groups) {
    all.push_back(&g);
    if (g.s == 2.0 || g.s == 3.0 || g.s == 6.0) study.push_back(&g);
  }
  return study.empty() ? all : study;
}

/// The bottom of a log axis: the decade below the smallest value that exceeds its error (a
/// value within its error of zero has a lower bar to the axis whatever the range), 1e-3 when
/// none does.
double log_floor(const std::vector<std::pair<double, double>>& values) {
  double lo = INFINITY;
  for (const auto& [v, e] : values)
    if (v > e && v > 0.0) lo = std::min(lo, v);
  return std::isfinite(lo) ? std::pow(10.0, std::floor(std::log10(lo))) : 1e-3;
}

/// Log axis limits that hold every I and the mu~0 markers at 0.16, on whole decades below.
std::pair<double, double> inertial_range(const std::vector<RheologyGroup>& groups) {
  double lo = mu0_marker_inertial_number, hi = mu0_marker_inertial_number;
  for (const RheologyGroup& g : groups)
    for (const ShearCase* c : g.points) {
      lo = std::min(lo, c->inertial_number - c->inertial_number_error);
      hi = std::max(hi, c->inertial_number + c->inertial_number_error);
    }
  if (!(lo > 0.0)) {
    lo = mu0_marker_inertial_number;
    for (const RheologyGroup& g : groups)
      for (const ShearCase* c : g.points) lo = std::min(lo, c->inertial_number);
  }
  return {std::pow(10.0, std::floor(std::log10(lo * 0.7))), hi * 1.8};
}

/// gnuplot's tics of a log I axis, labelled as powers of ten, or blank.
std::string decade_tics(double lo, double hi, bool labelled) {
  std::string t;
  for (int e = static_cast<int>(std::floor(std::log10(lo))); std::pow(10.0, e) <= hi * 1.0001; ++e)
    t += fmt::format("{}'{}' 1e{}", t.empty() ? "" : ", ", labelled ? fmt::format("10^{{{}}}", e) : "", e);
  return "(" + t + ")";
}

/// A `using` spec of the rows of one series with a positive value in `positive_column` (log
/// axes), every column guarded: gnuplot's autoscale still counts the y and error bars of a row
/// whose x alone is undefined.
std::string rows_of(int series, int positive_column, const std::vector<int>& columns) {
  const std::string cond = fmt::format("$1 == {} && ${} > 0", series, positive_column);
  std::string spec;
  for (int c : columns) spec += fmt::format("{}({} ? ${} : 1/0)", spec.empty() ? "" : ":", cond, c);
  return spec;
}

/// A case's mu~/mu~0 - 1 (panel b) and mu~ - mu~0 (the inset), each with the case's own error
/// (that of mu~0 moves a whole series and is in the fit table).
struct Derived {
  double scaled, scaled_error, shifted, shifted_error;
};

Derived derived_values(const ShearCase& c, double mu0) {
  return {c.mu_tilde / mu0 - 1.0, c.mu_tilde_error / mu0, c.mu_tilde - mu0, c.mu_tilde_error};
}

}  // namespace

std::string fig4_csv(const std::vector<RheologyGroup>& groups) {
  std::string csv =
      "series,label,s,fidelity,mu,case,seed,v_upp,pressure,I,I_err,I_bulk,I_nominal,mu_tilde,mu_tilde_err,"
      "mu_tilde_bulk,mu_tilde_bulk_err,steady,scaled,scaled_err,shifted,shifted_err\n";
  for (const RheologyGroup& g : groups)
    for (const ShearCase* c : g.points) {
      std::string derived = ",,,";
      if (g.fit) {
        const Derived d = derived_values(*c, g.fit->mu0);
        derived = fmt::format("{:.8g},{:.6g},{:.8g},{:.6g}", d.scaled, d.scaled_error, d.shifted, d.shifted_error);
      }
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", g.series, g.label,
                         format_number(g.s), g.fidelity, format_number(g.mu), c->id, c->seed, format_number(c->v_upp),
                         format_number(c->pressure), format_number(c->inertial_number),
                         format_number(c->inertial_number_error), format_number(c->inertial_number_bulk),
                         format_number(c->inertial_number_nominal), format_number(c->mu_tilde),
                         format_number(c->mu_tilde_error), format_number(c->mu_tilde_bulk),
                         format_number(c->mu_tilde_bulk_error), c->steady ? 1 : 0, derived);
    }
  return csv;
}

void write_fig4(const ShearResults& results, const std::vector<RheologyGroup>& groups, const std::string& folder,
                bool plot) {
  if (groups.empty()) throw Error(results.folder, "no finished shear case: nothing to draw for Fig. 4");
  make_folder(folder);
  write_text(folder, "fig4.csv", fig4_csv(groups));
  write_text(folder, "fig4_fits.csv", fits_csv(groups));
  write_text(folder, "fig4_fit_points.csv", fit_points_csv(groups));

  const std::map<double, int> dash = friction_dashes(groups);
  const auto [i_lo, i_hi] = inertial_range(groups);

  // The fit of each group as a gnuplot function, defined over the group's range of I only.
  std::string functions;
  for (const RheologyGroup& g : groups) {
    if (!g.fit) continue;
    functions += fmt::format(
        "law{0}(x) = (x >= {1:.17g} && x <= {2:.17g}) ? {3:.17g} + {4:.17g} * x**{5:.17g} : 1/0\n"
        "excess{0}(x) = (x >= {1:.17g} && x <= {2:.17g}) ? {4:.17g} * x**{5:.17g} : 1/0\n",
        g.series, g.points.front()->inertial_number, g.points.back()->inertial_number, g.fit->mu0, g.fit->d,
        g.fit->alpha);
  }

  // (a): points, fit lines, mu~0 markers, and the key (shapes by colour, mu by symbol and dash).
  const std::map<double, int> point = friction_points(groups);
  const std::vector<const RheologyGroup*> drawn = drawn_groups(groups);
  std::string panel_a;
  for (const RheologyGroup* g : drawn) {
    const std::string colour = shape_colour(g->s);
    panel_a += fmt::format(
        "  'fig4.csv' skip 1 using ($1 == {} ? $10 : 1/0):14:11:15 with xyerrorbars lc rgb '{}' pt {} ps 1.8 "
        "notitle, \\\n",
        g->series, colour, point.at(g->mu));
    if (!g->fit) continue;
    panel_a += fmt::format("  law{}(x) with lines lc rgb '{}' dt {} notitle, \\\n", g->series, colour, dash.at(g->mu));
    panel_a += fmt::format(
        "  'fig4_fits.csv' skip 1 using ($1 == {} ? {} : 1/0):11:12 with yerrorbars lc rgb '{}' pt {} ps 2.4 "
        "notitle, \\\n",
        g->series, mu0_marker_inertial_number, colour, point.at(g->mu) - 1);
  }
  std::map<double, std::string> drawn_shapes;  // s -> label
  std::set<double> drawn_mus;
  for (const RheologyGroup* g : drawn) drawn_shapes.emplace(g->s, g->shape_label), drawn_mus.insert(g->mu);
  for (const auto& [s, label] : drawn_shapes)
    panel_a += fmt::format("  keyentry with lines lc rgb '{}' lw 2 title '{}', \\\n", shape_colour(s), label);
  for (double mu : drawn_mus)
    panel_a += fmt::format("  keyentry with linespoints lc rgb '#000000' pt {} ps 1.8 dt {} title 'μ = {}', \\\n",
                           point.at(mu), dash.at(mu), format_number(mu));
  panel_a += "  keyentry with points lc rgb '#000000' pt 6 ps 2.4 title 'μ̃_0 (fit, open)'\n";

  // (b): the frictionless collapse with the study's 5 I^(1/2); the inset: frictional mu~ - mu~0.
  std::string panel_b, inset;
  std::set<double> collapse_shapes;
  std::vector<std::pair<double, double>> scaled, shifted;  // (value, error) for the log axes' floors
  for (const RheologyGroup* g : drawn) {
    if (!g->fit) continue;
    const std::string colour = shape_colour(g->s);
    for (const ShearCase* c : g->points) {
      const Derived d = derived_values(*c, g->fit->mu0);
      if (g->mu == 0.0) scaled.emplace_back(d.scaled, d.scaled_error);
      else shifted.emplace_back(d.shifted, d.shifted_error);
    }
    if (g->mu == 0.0) {
      collapse_shapes.insert(g->s);
      panel_b += fmt::format(
          "  'fig4.csv' skip 1 using {} with xyerrorbars lc rgb '{}' pt {} ps 1.8 title '{}', \\\n",
          rows_of(g->series, 19, {10, 19, 11, 20}), colour, point.at(g->mu), g->shape_label);
    } else {
      inset += fmt::format(
          "  'fig4.csv' skip 1 using {} with yerrorbars lc rgb '{}' pt {} ps 1.2 notitle, \\\n"
          "  excess{}(x) with lines lc rgb '{}' dt {} notitle, \\\n",
          rows_of(g->series, 21, {10, 21, 22}), colour, point.at(g->mu), g->series, colour, dash.at(g->mu));
    }
  }
  panel_b += "  5 * x**0.5 with lines lc rgb '#808080' dt 2 title '5 I^{1/2} (study)'\n";
  if (collapse_shapes.empty())
    panel_b = "  5 * x**0.5 with lines lc rgb '#808080' dt 2 title '5 I^{1/2} (study; no μ = 0 fit here)'\n";
  std::string inset_block;
  if (!inset.empty()) {
    inset += "  1/0 notitle\n";
    inset_block = fmt::format(
        "  # inset of (b): the frictional groups, mu~ - mu~0 (points <= 0 cannot be drawn on log axes)\n"
        "  set lmargin at screen 0.52\n  set rmargin at screen 0.955\n"
        "  set tmargin at screen 0.31\n  set bmargin at screen 0.115\n"
        "  set xtics {} font tiny offset 0, 0.4\n"
        "  set ytics 100 font tiny offset 0.6, 0\n"
        "  set yrange [{}:*]\n"
        "  set format y '10^{{%T}}'\n"
        "  unset xlabel\n  unset ylabel\n  unset label 1\n  set key off\n"
        "  set label 2 'μ > 0: μ̃ − μ̃_0' at graph 0.05, graph 0.86 font tiny\n"
        "  set object 1 rectangle from graph 0, graph 0 to graph 1, graph 1 behind fc rgb '#ffffff' fs solid "
        "noborder\n"
        "  plot \\\n{}"
        "  unset label 2\n  unset object 1\n",
        decade_tics(i_lo, i_hi, true), format_number(log_floor(shifted)), inset);
  }

  const std::string gp = fmt::format(
      "# Fig. 4 (PHYSICS.md 7.4): made by superdem-fig4 from {0}; rerun here with `gnuplot fig4.gp`.\n"
      "# (a) mu~(I), lines: mu~ = mu~0 + d I^alpha per (s, mu) (fig4_fits.csv), open symbols at I = 0.16: mu~0.\n"
      "# Colour: shape; symbol and dash: mu. Drawn: s = 2, 3, 6 as in the study when there (the CSVs have all).\n"
      "# (b) mu~/mu~0 - 1 of the mu = 0 groups, dashed: the study's 5 I^(1/2); inset: mu~ - mu~0, mu > 0.\n"
      "# Error bars: block errors of each run (mu~, and I in the bulk).\n"
      "set encoding utf8\n"
      "set datafile separator ','\n"
      "set logscale x\n"
      "set xrange [{1}:{2}]\n"
      "set samples 400\n"
      "{3}"
      "do for [t in 'png svg'] {{\n"
      "  if (t eq 'png') {{\n{4}  }} else {{\n{5}  }}\n"
      "  small = sprintf(',%g', 0.8 * fs)\n  tiny = sprintf(',%g', 0.72 * fs)\n"
      "  set multiplot\n"
      "  set lmargin at screen 0.17\n  set rmargin at screen 0.97\n"
      "  set tmargin at screen 0.985\n  set bmargin at screen 0.555\n"
      "  set xtics {6} font ',' . fs offset 0, 0\n  set ytics auto font ',' . fs offset 0, 0\n"
      "  set format y '%g'\n  unset logscale y\n  set mxtics 10\n"
      "  set autoscale yfix\n  set offsets 0, 0, graph 0.45, graph 0.06\n"
      "  unset xlabel\n"
      "  set ylabel 'μ̃'\n"
      "  set key top left maxrows 4 samplen 1.6 spacing 0.95 font small reverse Left width -2\n"
      "  set label 1 '(a)' at graph 0.91, graph 0.9\n"
      "  plot \\\n{7}"
      "  set tmargin at screen 0.545\n  set bmargin at screen 0.085\n"
      "  set offsets 0, 0, graph 0.06, graph 0.06\n"
      "  set xtics {8}\n"
      "  set logscale y\n  set format y '10^{{%T}}'\n  set yrange [{11}:*]\n"
      "  set xlabel 'I'\n"
      "  set ylabel 'μ̃/μ̃_0 − 1'\n"
      "  set key top left samplen 1.6 spacing 0.95 font small reverse Left width 0 maxrows 6\n"
      "  set label 1 '(b)' at graph 0.04, graph 0.06\n"
      "  plot \\\n{9}"
      "{10}"
      "  unset multiplot\n"
      "  unset label 1\n  set key default\n  unset logscale y\n  set ytics autofreq\n"
      "}}\n",
      results.folder, format_number(i_lo), format_number(i_hi), functions, "    " + png_terminal(1.45, "fig4.png"),
      "    " + svg_terminal(1.45, "fig4.svg"), decade_tics(i_lo, i_hi, false), panel_a, decade_tics(i_lo, i_hi, true),
      panel_b, inset_block, format_number(0.1 * log_floor(scaled)));  // a decade below the data: room for the inset
  write_text(folder, "fig4.gp", gp);
  if (plot) run_gnuplot(folder, "fig4.gp");
}

}  // namespace superdem::analysis
