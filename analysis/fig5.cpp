#include "fig5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "fig2.hpp"
#include "io/error.hpp"
#include "output.hpp"

namespace superdem::analysis {

std::vector<StudyValue> fig5_study_values(const std::vector<RheologyGroup>& groups) {
  std::vector<StudyValue> out;
  for (const RheologyGroup& g : groups) {
    if (!g.fit) continue;
    if (g.mu == 0.0 && g.s == 2.0 && g.fidelity != "star")
      out.push_back({"mu0", g.s, g.fidelity, g.mu, 0.10, 0.0,
                     "frictionless spheres: Peyneau & Roux 2008 (PHYSICS.md section 8; approximate)"});
    if (g.mu == 0.0)
      out.push_back({"d", g.s, g.fidelity, g.mu, 5.0 * g.fit->mu0, 5.0 * g.fit->mu0_error,
                     "the study: d(mu = 0) ~ 5 mu0 (applied to our mu0)"});
    out.push_back({"alpha", g.s, g.fidelity, g.mu, g.mu == 0.0 ? 0.5 : 1.0, 0.0,
                   g.mu == 0.0 ? "the study: alpha(mu = 0) ~ 0.5" : "the study: alpha(mu > 0) ~ 1"});
  }
  return out;
}

std::string fig5_study_csv(const std::vector<StudyValue>& values) {
  std::string csv = "quantity,s,fidelity,mu,mu_plot,value,error,source\n";
  for (const StudyValue& v : values)
    csv += fmt::format("{},{},{},{},{},{:.10g},{:.6g},{}\n", v.quantity, format_number(v.s), v.fidelity,
                       format_number(v.mu), format_number(v.mu > 0.0 ? v.mu : mu_zero_plotted_at), v.value, v.error,
                       v.source);
  return csv;
}

void write_fig5(const ShearResults& results, const std::vector<RheologyGroup>& groups, const std::string& folder,
                bool plot) {
  bool any_fit = false;
  for (const RheologyGroup& g : groups) any_fit = any_fit || g.fit.has_value();
  if (!any_fit)
    throw Error(results.folder, "no (s, mu) group has a rheology fit: nothing to draw for Fig. 5 (see fig4_fits.csv "
                                "or the lines above for why)");
  make_folder(folder);
  write_text(folder, "fig5.csv", fits_csv(groups));
  write_text(folder, "fig5_study.csv", fig5_study_csv(fig5_study_values(groups)));

  // One series per shape (s, fidelity), its groups contiguous in the table (sorted by s, fidelity, mu).
  std::map<std::tuple<double, int, std::string>, const RheologyGroup*> shapes;
  for (const RheologyGroup& g : groups)
    if (g.fit) shapes.emplace(std::tuple<double, int, std::string>{g.s, g.fidelity == "star" ? 1 : 0, g.fidelity}, &g);
  // Rows are chosen by a condition on x and on y alike: gnuplot's autoscale still counts the y
  // (and error bars) of a row whose x alone is undefined. The study's open symbols go first, so
  // that ours stay visible where the two coincide.
  auto ours = [](const RheologyGroup& g, int column) {
    const std::string cond = fmt::format("column(3) == {} && strcol(4) eq '{}'", format_number(g.s), g.fidelity);
    return fmt::format("({0} ? $6 : 1/0):({0} ? ${1} : 1/0):({0} ? ${2} : 1/0)", cond, column, column + 1);
  };
  auto study = [](const RheologyGroup& g, const std::string& quantity) {
    const std::string cond = fmt::format("strcol(1) eq '{}' && column(2) == {} && strcol(3) eq '{}'", quantity,
                                         format_number(g.s), g.fidelity);
    return fmt::format("({0} ? $5 : 1/0):({0} ? $6 : 1/0):({0} ? $7 : 1/0)", cond);
  };
  auto clauses = [&](int column, const std::string& quantity, bool titles) {
    std::string plot;
    for (const auto& [key, g] : shapes) {
      const bool star = g->fidelity == "star";
      plot += fmt::format(
          "  'fig5_study.csv' skip 1 using {} with yerrorbars lc rgb '{}' pt {} ps 2.4 notitle, \\\n",
          study(*g, quantity), shape_colour(g->s), shape_point(g->s) - 1);
      plot += fmt::format(
          "  'fig5.csv' skip 1 using {} with yerrorlines lc rgb '{}' pt {} ps {} dt {} {}, \\\n",
          ours(*g, column), shape_colour(g->s), star ? 3 : shape_point(g->s), star ? 2.2 : 1.8,
          star ? 2 : 1, titles ? "title '" + g->shape_label + "'" : "notitle");
    }
    plot += titles ? "  keyentry with points lc rgb '#000000' pt 6 ps 2.4 title 'study, refs.'\n" : "  1/0 notitle\n";
    return plot;
  };
  // d on a log axis over its values (ours and the study's) times 1/3 .. 3, error bars running off
  // the frame: a badly determined d (a frictional fit whose alpha wanders) has a resampling error
  // far larger than d itself, which on an autoscaled axis would flatten every other point.
  std::string d_axis = "  unset logscale y\n  set yrange [*:*]\n  set format y '%g'\n";
  {
    double lo = INFINITY, hi = 0.0;
    for (const RheologyGroup& g : groups)
      if (g.fit) lo = std::min(lo, g.fit->d), hi = std::max(hi, g.fit->d);
    for (const StudyValue& v : fig5_study_values(groups))
      if (v.quantity == "d") lo = std::min(lo, v.value), hi = std::max(hi, v.value);
    if (lo > 0.0 && std::isfinite(lo))
      d_axis = fmt::format("  set logscale y\n  set yrange [{:.4g}:{:.4g}]\n  set format y '%g'\n", lo / 3.0, hi * 3.0);
  }
  const std::string linear_axis = "  unset logscale y\n  set yrange [*:*]\n";
  const std::string xtics_labelled = "set xtics ('0' 5e-4, '10^{-3}' 1e-3, '10^{-2}' 1e-2, '10^{-1}' 0.1, '1' 1)\n";
  const std::string xtics_blank = "set xtics ('' 5e-4, '' 1e-3, '' 1e-2, '' 0.1, '' 1)\n";
  const std::string gp = fmt::format(
      "# Fig. 5 (PHYSICS.md 7.5): made by superdem-fig5 from {}; rerun here with `gnuplot fig5.gp`.\n"
      "# The fit parameters of mu~ = mu~0 + d I^alpha (fig5.csv) against mu; mu = 0 is drawn at 5e-4.\n"
      "# Error bars: the fits' resampling errors. Open symbols: the study's values (fig5_study.csv).\n"
      "set encoding utf8\n"
      "set datafile separator ','\n"
      "set logscale x\n"
      "set xrange [3e-4:1.6]\n"
      "set mxtics 10\n"
      "set autoscale yfix\n"
      "set offsets 0, 0, graph 0.1, graph 0.1\n"
      "do for [t in 'png svg'] {{\n"
      "  if (t eq 'png') {{\n{}  }} else {{\n{}  }}\n"
      "  small = sprintf(',%g', 0.8 * fs)\n  tiny = sprintf(',%g', 0.72 * fs)\n"
      "  set multiplot layout 3,1 margins 0.17,0.97,0.08,0.985 spacing 0,0.012\n"
      "  unset xlabel\n  {}"
      "  set key top left samplen 1.5 spacing 0.95 font small reverse Left maxrows 3\n"
      "  set ylabel 'μ̃_0'\n"
      "  set label 1 '(a)' at graph 0.93, graph 0.1\n"
      "  plot \\\n{}"
      "  set key off\n"
      "{}"
      "  set ylabel 'd'\n"
      "  set label 1 '(b)' at graph 0.93, graph 0.1\n"
      "  plot \\\n{}"
      "  {}"
      "{}"
      "  set xlabel 'μ'\n"
      "  set ylabel 'α'\n"
      "  set label 1 '(c)' at graph 0.93, graph 0.1\n"
      "  plot \\\n{}"
      "  unset multiplot\n"
      "  set key on\n  unset logscale y\n  set yrange [*:*]\n"
      "}}\n",
      results.folder, "    " + png_terminal(1.7, "fig5.png"), "    " + svg_terminal(1.7, "fig5.svg"), xtics_blank,
      clauses(11, "mu0", true), d_axis, clauses(13, "d", false), xtics_labelled, linear_axis,
      clauses(15, "alpha", false));
  write_text(folder, "fig5.gp", gp);
  if (plot) run_gnuplot(folder, "fig5.gp");
}

}  // namespace superdem::analysis
