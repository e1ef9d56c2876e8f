#!/usr/bin/env bash
# Installs every Debian package Hair Studio needs (idempotent; run as root or with sudo on
# Debian 12) and configures + builds the release preset.
# Usage: scripts/setup.sh [--no-build] [preset]
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libglm-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libtbb-dev libnanoflann-dev libssl-dev zlib1g-dev
  libvtk9-qt-dev qtbase5-dev xvfb xauth
  python3-dev pybind11-dev python3-numpy python3-pytest
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

[ "${1:-}" = "--no-build" ] && exit 0
preset="${1:-release}"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
