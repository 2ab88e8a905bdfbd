#pragma once
/// The output folder of one run (`results/<campaign>/<case>/` or `superdem run -o DIR`):
///   case.json          the resolved case
///   log.txt            the log (header lines start with #)
///   checkpoints/       checkpoint_<step>.h5, the newest `keep` verified ones
///   snapshots/         snapshot_<step>.h5 and snapshots.xdmf
///   result.json        written last, atomically: its presence means the run finished
/// Guarantee: nothing here deletes a checkpoint before a newer one has been read back and
/// verified, and no file outside the folder is written.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"

namespace superdem {

class RunFolder {
 public:
  explicit RunFolder(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  std::string checkpoint_folder() const { return file("checkpoints"); }
  std::string snapshot_folder() const { return file("snapshots"); }

  /// Checkpoint files present, newest first (by step in the name; partial files excluded).
  std::vector<std::string> checkpoints() const;

  /// The newest checkpoint that reads and verifies; every refused one is reported in `refusals`.
  std::optional<Checkpoint> newest_good_checkpoint(const std::string& case_digest,
                                                   std::vector<std::string>& refusals) const;

  /// Writes checkpoint_<step>.h5 atomically, reads it back, and only then removes checkpoints
  /// beyond the newest `keep`. Returns the file written.
  std::string write_checkpoint_verified(const SystemState& state, const CheckpointInfo& info, int keep) const;

  /// Keeps the log's header and the lines of steps <= `step` (a resumed run continues there).
  void truncate_log_after(std::int64_t step) const;

 private:
  std::string path_;
};

}  // namespace superdem
