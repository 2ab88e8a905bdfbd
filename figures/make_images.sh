#!/usr/bin/env bash
# Regenerates the rendered images of Fig. 1 (a, b, c) and Fig. 3 into figures/fig1/ and
# figures/fig3/ (render/README.md describes the renderer; figures/fig1/README.md and
# figures/fig3/README.md what each image is and how long it takes).
#
#   figures/make_images.sh [MU0_SNAPSHOT MU1_SNAPSHOT]
#
# MU0_SNAPSHOT, MU1_SNAPSHOT: jammed s = 6 packings at mu = 0 and mu = 1 (superdem snapshots or
# checkpoints, .h5). Without them the script takes the final state (the highest-step snapshot or
# checkpoint) of the first case folder matching results/packings/s6_mu0_* and s6_mu1_*. A snapshot's shapes come
# from its run folder's checkpoints (render/README.md, "Inputs").
# RENDER=path/to/superdem-render overrides the binary (default build/render/superdem-render);
# FIGURES=DIR writes DIR/fig1, DIR/fig3 instead of figures/ (for trial runs).
# Fig. 1a needs no packing and is always made; with no packings found, the script says so and
# stops after it with exit code 1.
#
# From a campaign's results, Fig. 1 is made by the analysis binary instead (`superdem-fig1
# results/<campaign> -o figures/fig1`, also run by `superdem figures`; analysis/fig1.hpp), which
# gives the renderer exactly the Fig. 1 arguments below, so both make the same PNG bytes from the
# same states. This script stays for what the binary does not do: explicit snapshots, folders
# without a campaign index (results/packings/), and Fig. 3's structures. Keep the two in step.
set -euo pipefail
cd "$(dirname "$0")/.."
RENDER=${RENDER:-build/render/superdem-render}
[ -x "$RENDER" ] || { echo "make_images.sh: no renderer at $RENDER (build the superdem-render target or set RENDER)" >&2; exit 2; }
OUT=${FIGURES:-figures}  # output root (for trials elsewhere)
mkdir -p "$OUT/fig1" "$OUT/fig3"

# The final state of the first case folder matching the pattern: the file of the highest step
# among its snapshots and checkpoints (the run's last checkpoint is its end state, which the
# last snapshot need not be). Names are zero-padded, so the step orders as text.
last_snapshot() {
  local dir file
  for dir in $1; do
    file=$( (ls "$dir"/snapshots/snapshot_*.h5 "$dir"/checkpoints/checkpoint_*.h5 2>/dev/null || true) |
      sed -E 's/.*_([0-9]+)\.h5$/\1 &/' | sort | tail -n 1 | cut -d' ' -f2-)
    if [ -n "$file" ]; then echo "$file"; return 0; fi
  done
  return 1
}

# Fig. 1a: the five committed clumps at the study's fills (s = 2, 2.5, 3, 4.5, 6), each under
# its ideal superball drawn translucent.
C=clumps
"$RENDER" clump $C/s2.txt $C/s2.5_f0.9866.txt $C/s3_f0.976.txt $C/s4.5_f0.9674.txt $C/s6_f0.9633.txt \
  --surface --labels --size 3000 --supersample 3 -o "$OUT"/fig1/fig1a_shapes.png

MU0=${1:-$(last_snapshot "results/packings/s6_mu0_*" || true)}
MU1=${2:-$(last_snapshot "results/packings/s6_mu1_*" || true)}
if [ -z "$MU0" ] || [ -z "$MU1" ]; then
  echo "make_images.sh: no s = 6 packing snapshots (results/packings/s6_mu0_*/snapshots, s6_mu1_*); give MU0_SNAPSHOT MU1_SNAPSHOT" >&2
  exit 1
fi
echo "make_images.sh: mu = 0: $MU0" >&2
echo "make_images.sh: mu = 1: $MU1" >&2

# Fig. 1b, c: every body of the packing whole, its centre wrapped into the periodic box (whole
# rounded cubes read better than bodies cut at the box, whose flat caps look like polyhedra),
# coloured by orientation (inverse pole figure: which body direction points up), and the same
# coloured by contact count on one common scale 0..12 so that the two frictions compare.
for pair in "b:0:$MU0" "c:1:$MU1"; do
  IFS=: read -r panel mu file <<<"$pair"
  "$RENDER" packing "$file" --colour-by orientation --size 2000 2000 --supersample 3 --margin 0.05 \
    -o "$OUT/fig1/fig1${panel}_s6_mu${mu}.png"
  "$RENDER" packing "$file" --colour-by contacts --range 0 12 --size 2000 2000 --supersample 3 --margin 0.05 \
    -o "$OUT/fig1/fig1${panel}_s6_mu${mu}_contacts.png"
done

# Fig. 3: the most typical local structures (render/structure.hpp states the rule): face-face
# and face-face-face from the mu = 0 packing, where face-face contacts make the g(r) peak;
# edge-face from mu = 1, where they replace them. Each image has its JSON report beside it
# (bodies, separation, class peak, disorientation, the rule's numbers, the topology counts).
"$RENDER" structure "$MU0" --kind face-face --size 1600 --supersample 3 --margin 0.06 \
  -o "$OUT"/fig3/fig3_face_face_mu0.png
"$RENDER" structure "$MU1" --kind edge-face --size 1600 --supersample 3 --margin 0.06 \
  -o "$OUT"/fig3/fig3_edge_face_mu1.png
"$RENDER" structure "$MU0" --kind face-face-face --size 1600 --supersample 3 --margin 0.06 \
  -o "$OUT"/fig3/fig3_face_face_face_mu0.png
