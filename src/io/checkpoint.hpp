#pragma once
/// HDF5 checkpoints: exactly the SystemState (README "Checkpoint files" documents the layout),
/// the resolved case and the code version, so that a run restored from one continues bit for
/// bit. Its content is independent of how the bodies were ordered in memory: bodies are
/// written sorted by id, the contact history by its key.
///
/// Guarantees:
///  - write_checkpoint is atomic: it writes `<path>.partial`, fsyncs it, renames it over `path`
///    and fsyncs the folder; a crash at any moment leaves either the old file or the new one;
///  - every checkpoint carries a 64-bit checksum of all its content, verified by the reader;
///  - read_checkpoint refuses (superdem::Error with the reason) a missing, truncated, damaged
///    or foreign file, a newer format, and, with `expected_case_digest`, another case's file.
#include <cstdint>
#include <optional>
#include <string>

#include "state/system_state.hpp"

namespace superdem {

inline constexpr std::int64_t checkpoint_format_version = 1;

struct CheckpointInfo {
  std::string code_version;
  std::string case_json;    ///< the resolved case, as written
  std::string case_digest;  ///< digest of the case's physics (case_digest())
  std::string protocol;     ///< protocol state as JSON text ("{}" when the run has none)
};

void write_checkpoint(const std::string& path, const SystemState& state, const CheckpointInfo& info);

struct Checkpoint {
  SystemState state;
  CheckpointInfo info;
};

Checkpoint read_checkpoint(const std::string& path, const std::optional<std::string>& expected_case_digest = {});

/// FNV-1a 64 of a byte string, as 16 hex digits.
std::string digest_hex(const std::string& bytes);

}  // namespace superdem
