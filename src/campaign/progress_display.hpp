#pragma once
/// Live progress of a campaign: one line per running case (phase, simulated time, fraction,
/// steps/s, ETA) and a campaign total. On a terminal the block is redrawn in place (ANSI cursor
/// up, clear to the end of the screen); otherwise (a file, a pipe, a batch log) it is printed
/// as plain lines, never with `\r` or escape codes. Events (a case started, finished, failed)
/// are printed at once, above the live block; the block itself at most every `interval`
/// seconds.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "campaign/case_folder.hpp"

namespace superdem {

/// "45s", "12m05s", "3h20m", "2d04h"; "?" when unknown.
std::string format_duration(std::optional<double> seconds);

/// One case's progress line: `s3_mu0.1_seed1  run  t 5.2/20  26.0%  1.23e+03 steps/s  ETA 1m10s`.
std::string progress_line(const std::string& id, std::size_t id_width, const CaseProgress& progress);

/// Counts of case states and the campaign's fraction done (finished cases count 1, the others
/// their own fraction, unknown ones 0), and its ETA when known.
struct CampaignTotals {
  std::size_t cases = 0, finished = 0, running = 0, interrupted = 0, failed = 0, pending = 0;
  double fraction = 0.0;
};
/// `eta` is left out when `with_eta` is false (`status` has no rate to go by).
std::string totals_line(const std::string& campaign, const CampaignTotals& totals, std::optional<double> eta,
                        bool with_eta = true);

class ProgressDisplay {
 public:
  ProgressDisplay(std::FILE* out, bool terminal, double interval_seconds);
  /// Prints one line at once (above the live block on a terminal).
  void event(const std::string& line);
  /// Shows the live block if `interval` has passed since the last one (or `force`).
  void update(const std::vector<std::string>& lines, bool force = false);
  bool terminal() const { return terminal_; }
  /// Whether `update` would show the block now.
  bool due() const;

 private:
  void erase_block();
  std::string fit(const std::string& line) const;
  std::FILE* out_;
  bool terminal_;
  double interval_;
  double last_shown_ = -1e300;
  std::size_t drawn_ = 0;  ///< lines of the live block on the terminal now
  std::vector<std::string> block_;
};

}  // namespace superdem
