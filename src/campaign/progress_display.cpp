#include "campaign/progress_display.hpp"

#include <fmt/format.h>

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

namespace superdem {

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string format_duration(std::optional<double> seconds) {
  if (!seconds || !std::isfinite(*seconds) || *seconds < 0) return "?";
  if (*seconds < 9.95) return fmt::format("{:.1f}s", *seconds);
  const auto s = static_cast<long long>(std::llround(*seconds));
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  if (s < 86400) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  return fmt::format("{}d{:02}h", s / 86400, (s % 86400) / 3600);
}

std::string progress_line(const std::string& id, std::size_t id_width, const CaseProgress& p) {
  std::string line = fmt::format("  {:<{}}  {:<8}", id, id_width, p.phase.empty() ? "starting" : p.phase);
  if (p.time) {
    line += p.end_time ? fmt::format("  t {:.4g}/{:.4g}", *p.time, *p.end_time) : fmt::format("  t {:.4g}", *p.time);
  } else if (p.step) {
    line += fmt::format("  step {}", *p.step);
  }
  line += p.fraction ? fmt::format("  {:5.1f}%", 100.0 * *p.fraction) : std::string("      ?%");
  if (p.steps_per_second) line += fmt::format("  {:.3g} steps/s", *p.steps_per_second);
  line += "  ETA " + format_duration(eta_seconds(p));
  return line;
}

std::string totals_line(const std::string& campaign, const CampaignTotals& t, std::optional<double> eta, bool with_eta) {
  std::string line = fmt::format("campaign {}: {}/{} finished, {} running", campaign, t.finished, t.cases, t.running);
  if (t.pending) line += fmt::format(", {} pending", t.pending);
  if (t.interrupted) line += fmt::format(", {} interrupted", t.interrupted);
  if (t.failed) line += fmt::format(", {} failed", t.failed);
  line += fmt::format("; {:.1f}% done", 100.0 * t.fraction);
  if (with_eta) line += ", ETA " + format_duration(eta);
  return line;
}

ProgressDisplay::ProgressDisplay(std::FILE* out, bool terminal, double interval_seconds)
    : out_(out), terminal_(terminal), interval_(interval_seconds) {}

std::string ProgressDisplay::fit(const std::string& line) const {
  // A line wider than the terminal wraps, and the block would no longer be erased by moving
  // up one row per line: cut it to the width.
  winsize w{};
  if (!terminal_ || ::ioctl(fileno(out_), TIOCGWINSZ, &w) != 0 || w.ws_col < 20) return line;
  return line.size() < w.ws_col ? line : line.substr(0, w.ws_col - 1);
}

void ProgressDisplay::erase_block() {
  if (terminal_ && drawn_ > 0) fmt::print(out_, "\x1b[{}A\r\x1b[J", drawn_);  // up, column 1, clear below
  drawn_ = 0;
}

void ProgressDisplay::event(const std::string& line) {
  erase_block();
  fmt::print(out_, "{}\n", line);
  if (terminal_) {
    for (const std::string& l : block_) fmt::print(out_, "{}\n", fit(l));
    drawn_ = block_.size();
  }
  std::fflush(out_);
}

bool ProgressDisplay::due() const { return now_seconds() - last_shown_ >= interval_; }

void ProgressDisplay::update(const std::vector<std::string>& lines, bool force) {
  const double now = now_seconds();
  if (!force && now - last_shown_ < interval_) return;
  last_shown_ = now;
  block_ = lines;
  erase_block();
  for (const std::string& l : lines) fmt::print(out_, "{}\n", fit(l));
  drawn_ = terminal_ ? lines.size() : 0;
  std::fflush(out_);
}

}  // namespace superdem
