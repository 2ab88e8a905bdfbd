#pragma once
/// Light snapshot files for the renderer and the analysis: body poses (and, when asked, the
/// touching sphere pairs), one HDF5 file per frame, and an XDMF index beside them so ParaView
/// or VisIt open a run's snapshots as a time series (bodies as points carrying id, shape,
/// orientation and velocity). Written atomically like checkpoints.
#include <string>
#include <vector>

#include "state/system_state.hpp"

namespace superdem {

struct SnapshotFrame {
  std::string file;  ///< file name, relative to the snapshot folder
  std::int64_t step;
  double time;
  std::size_t bodies;
};

/// Writes `folder/snapshot_<step>.h5`; with `contacts`, also the touching sphere pairs.
SnapshotFrame write_snapshot(const std::string& folder, const SystemState& state, bool contacts);

/// Rewrites `folder/snapshots.xdmf` (atomically) listing `frames` as a temporal collection.
void write_xdmf(const std::string& folder, const std::vector<SnapshotFrame>& frames);

/// The frames already in a folder (from its snapshot files), in step order.
std::vector<SnapshotFrame> list_snapshots(const std::string& folder);

}  // namespace superdem
