#pragma once
/// Writing a figure: its CSV files and gnuplot script into one folder, then gnuplot.
///
/// Guarantees: files are written whole (to `<name>.tmp`, then renamed), so a reader never sees
/// half a CSV; gnuplot is started by argument vector (fork + execvp, never a shell) in the
/// figure's folder, so the script names its data and outputs relative to itself and can be
/// rerun by hand there (`gnuplot fig2.gp`); a failing gnuplot is an Error naming the script.
#include <string>
#include <vector>

namespace superdem::analysis {

/// `items` joined by `separator` ("a b c" for a CSV's list of case ids).
std::string joined(const std::vector<std::string>& items, const std::string& separator);

/// Creates `folder` (and its parents) if needed.
void make_folder(const std::string& folder);

/// Writes `text` to `folder/name` atomically.
void write_text(const std::string& folder, const std::string& name, const std::string& text);

/// Runs `gnuplot script` with `folder` as its working directory; throws on failure.
void run_gnuplot(const std::string& folder, const std::string& script);

/// The gnuplot terminals used by every figure, one string each: a PNG at journal column width
/// (3.4 in at 300 dpi = 1020 px wide; fonts and lines scaled to match) and an SVG of the same
/// layout. `height_over_width` sets the aspect. Both set the gnuplot variable `fs`, the base
/// font size, so that a script can scale smaller type (insets) from it.
std::string png_terminal(double height_over_width, const std::string& output);
std::string svg_terminal(double height_over_width, const std::string& output);

}  // namespace superdem::analysis
