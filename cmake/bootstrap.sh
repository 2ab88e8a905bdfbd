#!/usr/bin/env bash
# Sets superdem up on a Debian 12 machine and runs one thing. Idempotent: installs only the
# Debian packages that are missing (as root), configures and builds a Release tree in build/.
#
#   bash cmake/bootstrap.sh demo    # set up, build, run the demo (minutes)
#   bash cmake/bootstrap.sh test    # set up, build, run the test suite (all but the `slow` label)
#   bash cmake/bootstrap.sh build   # set up and build only
#   bash cmake/bootstrap.sh deps    # install the packages only
set -euo pipefail
action=${1:-build}
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
packages=(
  build-essential cmake pkg-config git ca-certificates
  libeigen3-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libopenmpi-dev openmpi-bin libhdf5-openmpi-dev hdf5-tools
  libosmesa6-dev libpng-dev gnuplot-nox
  libgtest-dev libgmock-dev libbenchmark-dev
  python3
  slurm-wlm munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "bootstrap: missing Debian packages: ${missing[*]} (run as root to install them)" >&2
    exit 1
  fi
  echo "bootstrap: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
[ "$action" = deps ] && exit 0

jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"

# Open MPI refuses root unless told; more ranks than cores need oversubscription.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

case "$action" in
  build) ;;
  demo)
    # The demo campaigns: six 100-body packings (campaigns/demo.json, Figs. 2-3) and eight
    # short shear flows of 187 spheres (campaigns/demo_shear.json, Figs. 4-5); every case is
    # resumable, and run again a campaign skips what is finished.
    build/superdem campaign run campaigns/demo.json --jobs "$jobs"
    build/superdem campaign run campaigns/demo_shear.json --jobs "$jobs"
    build/superdem figures results/demo -o results/demo/figures
    build/superdem figures results/demo_shear -o results/demo_shear/figures
    ;;
  test)
    ctest --test-dir build -LE slow --output-on-failure -j"$jobs"
    ;;
  *)
    echo "bootstrap: unknown action \"$action\" (demo, test, build or deps)" >&2
    exit 2
    ;;
esac
