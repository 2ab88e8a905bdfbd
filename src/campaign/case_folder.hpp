#pragma once
/// The campaign's view of one case folder, `results/<campaign>/<id>/`. Beside the files of
/// `superdem run` (case.json, log.txt, checkpoints/, snapshots/, progress.json, result.json) the
/// runner keeps there, and nowhere else:
///   input.json    the case as given to `superdem run` (written before each launch)
///   output.txt    the case process's stdout and stderr, appended attempt after attempt
///   lock          flock()ed by the case process for as long as it runs; holds its pid
///   attempt.json  how the last attempt ended (exit code or signal, start and end times)
/// The lock is taken by the runner and inherited by the case process (the descriptor survives
/// exec), so it is held exactly as long as the case process (or the runner) lives, whichever
/// ends last, and the kernel drops it when they die, however they die: a stale lock file is
/// never mistaken for a running case.
#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace superdem {

enum class CaseState { pending, running, interrupted, failed, finished };
std::string state_name(CaseState state);

/// Live progress of a case: from progress.json (written by `superdem run` about once a second)
/// when it is there, otherwise from the log's last line and the resolved case.
struct CaseProgress {
  std::string phase;                         ///< "run", "compress", ... ("" when unknown)
  std::optional<std::int64_t> step;
  std::optional<double> time;                ///< simulated time
  std::optional<double> fraction;            ///< of the whole case, in [0, 1]
  std::optional<double> steps_per_second;
  std::optional<double> updated;             ///< unix seconds of progress.json
  std::optional<double> end_time;            ///< simulated time at the end, when known (plain runs)
  bool from_progress_file = false;
};

CaseProgress read_case_progress(const std::string& folder);

/// Seconds left: the steps still to go (from the fraction done at this step) at this rate.
std::optional<double> eta_seconds(const CaseProgress& progress);

/// The exclusive lock of a case folder (flock on `<folder>/lock`).
class CaseLock {
 public:
  /// Takes the lock, creating the folder and the lock file; nullopt if another process holds it.
  static std::optional<CaseLock> try_acquire(const std::string& folder);
  CaseLock(CaseLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  CaseLock& operator=(CaseLock&& other) noexcept;
  CaseLock(const CaseLock&) = delete;
  ~CaseLock();
  /// The descriptor, to be inherited by the case process (not close-on-exec).
  int fd() const { return fd_; }
  /// Records the pid of the process the lock now belongs to.
  void write_pid(pid_t pid) const;

 private:
  explicit CaseLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

/// If a process holds the case's lock: the pid written in it (0 if none was). Never creates
/// anything.
std::optional<long> lock_holder(const std::string& folder);

struct CaseStatus {
  CaseState state = CaseState::pending;
  CaseProgress progress;
  std::optional<long> pid;                     ///< of the running case process
  std::optional<std::int64_t> checkpoint_step;  ///< newest checkpoint file
  std::string detail;                          ///< how the last attempt ended, for failed ones
};

/// finished (result.json), running (lock held), failed (the last attempt failed), interrupted
/// (work done, not finished), pending (nothing yet). Reads only.
CaseStatus case_status(const std::string& folder);

/// The last `n` lines of a text file (its tail only is read).
std::vector<std::string> last_lines(const std::string& file, std::size_t n);

/// Writes a file atomically (`.partial`, then rename).
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace superdem
