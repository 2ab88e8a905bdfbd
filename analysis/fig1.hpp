#pragma once
/// Fig. 1 of the study (PHYSICS.md §7.1): the shapes and two jammed s = 6 packings, rendered.
///  (a) the five committed clumps at the study's fills (s = 2, 2.5, 3, 4.5, 6), each under its
///      ideal superball drawn translucent, labelled: needs no results, always made;
///  (b), (c) the final state of the first finished s = 6 packing case of the campaign at
///      mu = 0 (b) and mu = 1 (c), every body whole with its centre wrapped into the box,
///      coloured by orientation and, in a second image, by contact count on one scale 0..12.
/// The images and their settings are exactly those of figures/make_images.sh (the same
/// renderer arguments), so the two give the same PNG bytes from the same inputs.
///
/// Guarantees:
///  - every input is checked before anything is drawn: the campaign's results (read as every
///    figure reads them, analysis/results.hpp), the five clump files, the chosen final states
///    (read by the library: a damaged snapshot or checkpoint is an Error naming it), and the
///    renderer's executable when images are asked for;
///  - the images are made by the `superdem-render` executable, started by argument vector
///    (fork + execv, never a shell); its summary line is passed through to stderr and its
///    body count must equal the one read here from the file (a cross-check, else an error);
///  - `fig1.csv` (written whole, after the images) lists every panel image: the panel, the
///    image file, the colouring, the case, the source (clump files or the state file), the
///    number of bodies and, when rendered, the spheres drawn and given. With `plot` false no
///    image is made and the manifest still is, with the sphere columns empty (`--no-plot`
///    means "no images", as it means "no gnuplot" for the other figures).
///
/// Choices (and why):
///  - "Jammed" = a finished packing case (result.json with `/packing`): the packing protocol
///    writes its result only when its stopping audit has passed (src/protocols/packing.hpp).
///  - A case's final state is the file of the highest step among `snapshots/snapshot_<step>.h5`
///    and `checkpoints/checkpoint_<step>.h5` (the run's last checkpoint is its end state, which
///    its last snapshot need not be); on equal steps the snapshot, as make_images.sh's
///    `last_snapshot` (text sort of "step path") picks it. A case folder with neither is skipped
///    and the next matching case is taken, as the script does.
///  - Panels b and c are independent: a campaign with s = 6 at mu = 0 only gets a and b; each
///    missing panel is one line on stdout, not an error, since panel a is always made.
///  - The renderer is a separate program, not linked: the analysis library stays free of
///    OpenGL/OSMesa, the renderer's tested command line (its input checks, atomic PNG, exit
///    codes) is the interface, and a GL failure cannot take the figure binary down with it.
#include <string>
#include <vector>

#include "results.hpp"

namespace superdem::analysis {

struct Fig1Options {
  /// The committed clumps (clumps/ of the source tree the binary was built from).
  std::string clumps_folder = std::string(SUPERDEM_SOURCE_DIR) + "/clumps";
  /// The renderer's executable; empty: found beside the figure binary or in ../render/.
  std::string renderer;
  int shapes_width = 3000;  ///< panel a: width in px (the height follows the row of clumps)
  int packing_size = 2000;  ///< panels b, c: width = height, in px
  int supersample = 3;      ///< k x k supersampling of every image
};

/// The five clump files of panel a, in the order drawn (s = 2, 2.5, 3, 4.5, 6).
std::vector<std::string> fig1_clump_files(const std::string& clumps_folder);

/// The final state of a case folder (see "Choices"), or empty when it has neither snapshots nor
/// checkpoints.
std::string final_state_file(const std::string& case_folder);

/// The case drawn in one panel: which, and from what.
struct Fig1Packing {
  const PackingCase* packing = nullptr;
  std::string state_file;  ///< its final state
  long bodies = 0;         ///< bodies in that file (read by the library)
};

/// The first finished s = 6 packing at exactly `mu` that has a final state, or none (packing
/// null); cases of that kind without a state file are added to `skipped`.
Fig1Packing find_fig1_packing(const CampaignResults& results, double mu,
                              std::vector<SkippedCase>& skipped);

/// The renderer to use: `options.renderer`, or found next to `self` (the running executable):
/// beside it, then ../render/ (the build tree). Throws an Error naming what was looked for.
std::string find_renderer(const Fig1Options& options, const std::string& self);

/// Draws panel a always, b and c when the campaign has their cases, and writes fig1.csv.
/// `program` prefixes the messages. Returns the number of panels made (1 to 3).
int write_fig1(const CampaignResults& results, const std::string& folder, bool plot,
               const Fig1Options& options, const std::string& program);

}  // namespace superdem::analysis
