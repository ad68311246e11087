#!/usr/bin/env bash
# The main job: install, build, and run the transonic paper case (NACA 64A010,
# Mach 0.796, pitching about the quarter chord): steady Newton solve,
# frequency sweep, table (summary.txt) and figures (*.png) in
# out/naca64a010_m0796/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/sdeu run cases/naca64a010_m0796.opts "$@"
echo "results: out/naca64a010_m0796/summary.txt and out/naca64a010_m0796/*.png"
