#!/usr/bin/env bash
# Installs what sdeu needs from Debian 12's packages (idempotent: nothing is
# fetched when everything is there). Run as root, or with sudo available.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libpetsc-real-dev libpetsc-complex-dev   # PETSc 3.18, both flavours (with SuiteSparse, MUMPS)
  libeigen3-dev                            # Eigen 3.4 (AutoDiffScalar)
  libsuitesparse-dev
  libopenmpi-dev openmpi-bin
  libgtest-dev
  libcgns-dev                              # CGNS 3.4 (HDF5): grid and solution files
  cgns-convert                             # cgnslist, cgnscheck (tests of the CGNS files)
  python3 python3-matplotlib               # figures
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
