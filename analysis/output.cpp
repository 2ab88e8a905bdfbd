#include "output.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/error.hpp"
#include "io/process.hpp"

namespace superdem::analysis {

namespace fs = std::filesystem;

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

void make_folder(const std::string& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder)) throw Error(folder, "cannot create the folder: " + ec.message());
}

void write_text(const std::string& folder, const std::string& name, const std::string& text) {
  const fs::path target = fs::path(folder) / name;
  const fs::path tmp = fs::path(folder) / (name + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(tmp.string(), "cannot be written");
    out << text;
    out.flush();
    if (!out) throw Error(tmp.string(), "write failed");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) throw Error(target.string(), "cannot be written: " + ec.message());
}

void run_gnuplot(const std::string& folder, const std::string& script) {
  const int code = run_in_folder({"gnuplot", script}, folder);
  const std::string where = (fs::path(folder) / script).string();
  if (code == 127)
    throw Error(where, "gnuplot could not be started (is gnuplot installed? Debian: gnuplot-nox)");
  if (code != 0) throw Error(where, fmt::format("gnuplot failed (exit status {}); its messages are above", code));
}

// 3.4 in wide at 300 dpi; 8.5 pt type at 300 dpi is about 35 px, which pngcairo's point size
// (at its nominal 72 dpi, scaled by the canvas) reaches with ',26'. The SVG is the same page at
// 96 px per inch (326 px), with the type at its real size.
std::string png_terminal(double height_over_width, const std::string& output) {
  return fmt::format("set terminal pngcairo enhanced size 1020,{} font 'DejaVu Sans,24' linewidth 3\n"
                     "set output '{}'\nfs = 24\n",
                     static_cast<int>(1020 * height_over_width), output);
}

std::string svg_terminal(double height_over_width, const std::string& output) {
  return fmt::format("set terminal svg enhanced size 340,{} font 'DejaVu Sans,8' linewidth 1\n"
                     "set output '{}'\nfs = 8\n",
                     static_cast<int>(340 * height_over_width), output);
}

}  // namespace superdem::analysis
