#pragma once
/// Every input the renderer reads, as one thing: a SystemState the library's measurements work on
/// (contacts, g(r), contact topology) and the shape geometry the renderer draws.
///
/// Inputs: superdem HDF5 snapshots (`snapshots/snapshot_<step>.h5`) and checkpoints (told apart
/// by their `format` attribute, not by the name), and body states text files with one clump file.
/// Guarantees: either a complete input or a superdem::Error naming the file (one line, exit 2 in
/// the command); bodies keep the file's order; the drawn spheres are exactly the spheres the
/// library's contact detection uses (one body frame for both).
///
/// Where the shapes come from, in this order: a checkpoint's own shapes; a snapshot's `shapes/`
/// group if it has one; `--clump FILE` if given (one shape for every body); the newest verifying
/// checkpoint of the snapshot's run folder (`<run>/checkpoints/`, which holds the run's shapes
/// exactly). The superball exponent and half-width of each shape (for `--draw superballs` and
/// the translucent surface) come from `--s`, else the resolved case's `shapes[k].s` and `size`,
/// else the header of the clump file the case names.
#include <optional>
#include <string>
#include <vector>

#include "scene.hpp"
#include "state/system_state.hpp"

namespace superdem::render {

struct InputOptions {
  std::string clump;      ///< clump file: required for text states, a fallback for snapshots
  std::vector<double> s;  ///< superball exponents: one for all shapes or one per shape
};

enum class InputKind { snapshot, checkpoint, text };

struct StateInput {
  InputKind kind = InputKind::text;
  SystemState state;                  ///< shapes, bodies, box; the contact history when known
  std::vector<ShapeGeometry> shapes;  ///< per state shape, for drawing
  std::string shapes_source;          ///< where the shapes came from, for the summary line
  /// The state's contact_history is the set of touching sphere pairs (a checkpoint, or a
  /// snapshot written with contacts); otherwise contacts are computed from the geometry.
  bool contacts_in_file = false;
};

/// True if the file starts with the HDF5 signature (a missing file is not HDF5).
bool is_hdf5_file(const std::string& file);

StateInput read_state_input(const std::string& file, const InputOptions& options);

/// The packing to draw: poses, box (periodic inputs), shapes; species = shape index.
Packing packing_of(const StateInput& input);

/// The number of touching bodies of each body (slot order): from the file's touching pairs when
/// it has them, else from the library's contact detection on the state (Simulation::contacts,
/// grouped by measure/body_contacts). Wall contacts do not count.
std::vector<int> contact_counts(const StateInput& input);

}  // namespace superdem::render
