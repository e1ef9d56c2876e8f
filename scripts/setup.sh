#!/usr/bin/env bash
# Installs every Debian package Hair Studio needs (idempotent; run as root or with sudo on
# Debian 12), the venv with usd-core that the USD validity test uses (build/venv, from PyPI),
# and configures + builds the release preset.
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
  python3-venv clang-format-14
  snakemake python3-distributed  # the sweep examples' engines (docs/experiments.md)
  python3-matplotlib  # scripts/plot_fit.py: a fit's figures against K as a PNG (docs/fit.md)
  blender  # client tests: Blender 3.4 imports our exports (113 MB download, 448 MB, 14 s here)
  dpkg-dev desktop-file-utils shared-mime-info  # the Debian package and its test (docs/building.md)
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

# usd-core (the reference USD library) for tests/usd/validate_usda.py, in a venv of Debian's
# interpreter. Skipped when the pinned version is already there. Without network the build and
# the application still work: the warning says so, and the USD test fails loudly.
VENV=build/venv
want=$(sed -n 's/^usd-core==//p' tests/usd/requirements.txt)
have=$("$VENV/bin/python" -c "import importlib.metadata as m; print(m.version('usd-core'))" 2>/dev/null || true)
if [ "$have" != "$want" ]; then
  echo "setup: installing usd-core $want into $VENV"
  if ! { [ -x "$VENV/bin/python" ] || /usr/bin/python3 -m venv "$VENV"; } ||
     ! "$VENV/bin/pip" install --quiet --disable-pip-version-check -r tests/usd/requirements.txt; then
    echo "setup: WARNING: could not install usd-core into $VENV (no network to PyPI?);" \
         "the usd.validate_usda test will fail until scripts/setup.sh succeeds" >&2
  fi
fi

[ "${1:-}" = "--no-build" ] && exit 0
preset="${1:-release}"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
