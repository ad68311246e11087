#!/usr/bin/env bash
# sdeu grid on a coarse C-H grid of the shipped LANN wing: grid.json has the
# cell count, positive volumes, the wall, symmetry and far-field face counts
# of the C-H topology (the tip sheet and the wake cut matched as interior
# faces); a malformed planform file fails with a message naming its line.
set -euo pipefail
source "$(dirname "$0")/lib.bash"

COARSE="-grid_wing lann/lann.wing -grid_ni 40 -grid_ni_wake 8 -grid_nj 8 -grid_nk 10 -grid_nk_wing 6
        -grid_le_spacing 0.01 -grid_te_spacing 0.02 -grid_wall_spacing 0.02 -grid_root_spacing 0.1
        -grid_tip_spacing 0.05 -quiet"
# shellcheck disable=SC2086
expect_ok "sdeu grid, coarse LANN C-H grid" "$SDEU" grid $COARSE -output_dir lann
check "grid.json: 3D, 40 x 8 x 10 cells" "$(json lann/grid.json "j['dim'] == 3 and j['cells'] == 3200 and j['blocks'][0]['nk'] == 10")"
check "grid.json: positive volumes" "$(json lann/grid.json "j['min_volume'] > 0")"
# wall: 24 surface cells x 6 spanwise; symmetry plane: 40 x 8; far field: j-max 40 x 10,
# i-min/i-max 2 x 8 x 10, k-max 40 x 8; no unmatched cut face
check "grid.json: wall faces 24 x 6" "$(json lann/grid.json "j['wall_faces'] == 144")"
check "grid.json: symmetry faces 40 x 8" "$(json lann/grid.json "j['symmetry_faces'] == 320")"
check "grid.json: far-field faces" "$(json lann/grid.json "j['farfield_faces'] == 400 + 160 + 320")"
check "grid.json: skewness and aspect ratio reported" \
  "$(json lann/grid.json "0 <= j['max_skewness'] <= 1 and j['max_aspect_ratio'] >= 1")"
check "grid.xyz written" "$(test -s lann/grid.xyz && echo True || echo False)"

# a planform file with a malformed line: file and line named
printf '# y x_le z_le chord twist section\n0 0 0 1 0 naca0012\n0.5 0 0 1 naca0012\n' > bad.wing
expect_fail "malformed planform line" "bad.wing' line 3: expected 6 fields" "$SDEU" grid -grid_wing bad.wing -quiet
printf '0 0 0 1 0 naca0012\n1 0 0 0 0 naca0012\n' > zero.wing
expect_fail "zero chord" "zero.wing' line 2: chord 0 <= 0" "$SDEU" grid -grid_wing zero.wing -quiet
printf '0 0 0 1 0 naca0012\n1 0 0 1 0 missing.dat\n' > missing.wing
expect_fail "unknown section" "missing.wing' line 2: section 'missing.dat': unknown section" \
  "$SDEU" grid -grid_wing missing.wing -quiet
expect_fail "odd surface cell count" "leaves 25 surface cells \(need an even number" \
  "$SDEU" grid -grid_wing lann/lann.wing -grid_ni 41 -grid_ni_wake 8 -quiet
# the swept far field: at 11 root chords from each local mid-chord, the tip slice's upstream
# boundary comes within 9.4 root chords of the root
expect_fail "far field too close" "-grid_farfield 11 puts the far field as close as 9.35.* root chords" \
  "$SDEU" grid -grid_wing lann/lann.wing -grid_farfield 11 -quiet
finish
