#!/usr/bin/env bash
# Installs every dependency of superdem from Debian 12's archive (idempotent), then configures
# and builds a Release tree in build/. Run as root on a fresh machine; re-running is cheap.
#   bash cmake/bootstrap.sh            # deps + build
#   SUPERDEM_NO_BUILD=1 bash cmake/bootstrap.sh   # deps only
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libopenmpi-dev openmpi-bin libhdf5-openmpi-dev hdf5-tools
  libosmesa6-dev libpng-dev gnuplot-nox
  libgtest-dev libgmock-dev libbenchmark-dev
  python3
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "bootstrap: missing packages (${missing[*]}); run as root to install them" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
[ "${SUPERDEM_NO_BUILD:-0}" = 1 ] && exit 0
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j"$(nproc)"
