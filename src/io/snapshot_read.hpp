#pragma once
/// Reading snapshot files (`snapshots/snapshot_<step>.h5`, written by io/snapshot.hpp) back into
/// the library's types, for the renderer and the analysis.
///
/// Guarantees:
///  - read_snapshot either returns a complete, consistent frame or throws superdem::Error whose
///    where() names the file (and the dataset): a missing, truncated, damaged or foreign file, a
///    newer format, datasets of inconsistent lengths, non-finite values, a quaternion that is not
///    of unit length (to 1e-6; values are kept exactly as stored), a repeated body id or a contact naming a
///    body that is not in the file;
///  - bodies keep the file's order (sorted by id, as written);
///  - the snapshot layout holds no shapes today (README "Snapshots"); a file that carries a
///    `shapes/` group in the checkpoint's layout (`shapes/properties`, `shapes/spheres_<k>`) has
///    them read too, otherwise the shapes come from the run's checkpoint (run_checkpoint_for):
///    a run's shapes never change, and its checkpoints carry them exactly.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "state/system_state.hpp"

namespace superdem {

/// One touching sphere pair of a snapshot (body ids, sphere indices in their shapes).
struct SnapshotContact {
  std::int64_t body_i = 0, body_j = 0;
  std::int32_t sphere_i = 0, sphere_j = 0;
};

struct Snapshot {
  std::string path;
  std::int64_t step = 0;
  double time = 0.0;
  Bodies bodies;  ///< id, shape, position, orientation, velocity (the rest zero)
  Box box;        ///< lo, length, tilt_xy; periodic flags are not stored (all true here)
  /// The touching sphere pairs, when the snapshot was written with contacts.
  std::optional<std::vector<SnapshotContact>> contacts;
  /// The shapes, when the file carries them (see above); empty otherwise.
  std::vector<Shape> shapes;
};

Snapshot read_snapshot(const std::string& path);

/// The newest checkpoint of the run a snapshot belongs to (`<snapshot folder>/../checkpoints/
/// checkpoint_<step>.h5`) that reads and verifies, or nothing if there is none. Damaged
/// checkpoints are skipped, as a resuming run skips them.
std::optional<std::string> run_checkpoint_for(const std::string& snapshot_path);

/// The snapshot as a SystemState with `shapes` (and the periodic flags and walls of `like`,
/// e.g. the run's checkpoint state, when given). The contact history holds the snapshot's
/// touching pairs with zero springs. Throws superdem::Error (naming the snapshot) if a body
/// names a shape that `shapes` lacks.
SystemState snapshot_state(const Snapshot& snapshot, const std::vector<Shape>& shapes,
                           const SystemState* like = nullptr);

}  // namespace superdem
