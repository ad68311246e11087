#!/usr/bin/env bash
# CGNS files from the command line: `sdeu grid` writes grid.cgns (valid for
# cgnscheck, zones, ZoneBC and 1-to-1 connectivity listed by cgnslist); the
# steady and frequency-domain solutions on the grid read back from it equal
# those on the generated grid (C-grid with its wake cut, two-block H-grid,
# its one-layer 3D extrusion); steady.cgns and lfd.cgns hold the named
# solutions; missing and garbage files give messages.
set -euo pipefail
source "$(dirname "$0")/lib.bash"

command -v cgnslist > /dev/null && command -v cgnscheck > /dev/null ||
  { echo "FAIL: cgnslist / cgnscheck missing (Debian package cgns-convert, scripts/setup.sh)"; exit 1; }

# no errors from cgnscheck (its warnings: no dimensional exponents for nondimensional data)
valid() { cgnscheck "$1" > "$1.check" 2>&1 && ! grep -qiE "^ *error|[1-9][0-9]* errors" "$1.check"; }

# same_loads NAME A.json B.json EXPR: |EXPR(a) - EXPR(b)| <= 1e-12 (1 + |EXPR(a)|)
same_loads() {
  local name="$1" a="$2" b="$3" expr="$4"
  check "$name" "abs((lambda j: $expr)(__import__('json').load(open('$a'))) - (lambda j: $expr)(__import__('json').load(open('$b')))) <= 1e-12 * (1 + abs((lambda j: $expr)(__import__('json').load(open('$a')))))"
}

H="$SMALL -alpha 1"
C="-grid_ni 100 -grid_ni_wake 16 -grid_nj 16 -mach 0.5 -alpha 1.25 -quiet"
for case in H C H3; do
  case $case in
    H) opts="$H" ;;
    C) opts="$C" ;;
    H3) opts="$H -grid_extrude 0.5" ;;
  esac
  file_opts="${opts% -grid_extrude 0.5}" # the file is already 3D
  # shellcheck disable=SC2086
  {
    expect_ok "$case: sdeu grid" "$SDEU" grid $opts -output_dir "$case/gen"
    expect_ok "$case: steady on the generated grid" "$SDEU" steady $opts -output_dir "$case/gen"
    expect_ok "$case: steady on grid.cgns" "$SDEU" steady $file_opts -grid_file "$case/gen/grid.cgns" -output_dir "$case/file"
  }
  check "$case: grid.cgns is valid for cgnscheck" "$(valid "$case/gen/grid.cgns" && echo 1 || echo 0) == 1"
  check "$case: steady.cgns is valid for cgnscheck" "$(valid "$case/file/steady.cgns" && echo 1 || echo 0) == 1"
  same_loads "$case: C_L from grid.cgns" "$case/gen/steady.json" "$case/file/steady.json" "j['CL']"
  same_loads "$case: C_M from grid.cgns" "$case/gen/steady.json" "$case/file/steady.json" "j['CM']"
  check "$case: same residual history" "$(json "$case/gen/steady.json" "j['nonlinear_iterations']") == $(json "$case/file/steady.json" "j['nonlinear_iterations']")"
  list=$(cgnslist "$case/file/steady.cgns")
  check "$case: steady.cgns holds FlowSolution with the SIDS fields" \
    "$(echo "$list" | grep -cE '\+-(FlowSolution|Density|MomentumX|EnergyStagnationDensity|Pressure|Mach|CoefPressure)$') >= 7"
done

# the connectivity cgnslist shows: the H-grid's two zones with two 1-to-1
# interfaces each, the C-grid's zone with its wake cut both ways
hl=$(cgnslist H/gen/grid.cgns)
check "H: zones upper and lower" "$(echo "$hl" | grep -cE '\+-(upper|lower)$') == 2"
check "H: four 1-to-1 records" "$(echo "$hl" | grep -cE '\+-Interface[0-9]+$') == 4"
check "H: wall BCs in family Wall" "$(echo "$hl" | grep -cE '\+-Wall1$') == 2"
cl=$(cgnslist C/gen/grid.cgns)
check "C: the wake cut, both ways" "$(echo "$cl" | grep -cE '\+-Interface[0-9]+$') == 2"
check "H3: symmetry planes" "$(cgnslist H3/gen/grid.cgns | grep -cE '\+-Symmetry[0-9]+$') >= 2"

# frequency domain on the grid read from the file: lfd.cgns, same loads
# shellcheck disable=SC2086
{
  expect_ok "H: lfd on the generated grid" "$SDEU" lfd $H -lfd_k_red 0.5 -lfd_modes pitch,plunge -output_dir H/gen
  expect_ok "H: lfd on grid.cgns" "$SDEU" lfd $H -grid_file H/gen/grid.cgns -lfd_k_red 0.5 -lfd_modes pitch,plunge -output_dir H/file
}
for part in 0 1; do
  same_loads "H: lfd C_L (part $part) from grid.cgns" H/gen/lfd.json H/file/lfd.json "j['results'][0]['CL'][$part]"
  same_loads "H: lfd C_M plunge (part $part) from grid.cgns" H/gen/lfd.json H/file/lfd.json "j['results'][1]['CM'][$part]"
done
check "H: lfd.cgns is valid for cgnscheck" "$(valid H/file/lfd.cgns && echo 1 || echo 0) == 1"
ll=$(cgnslist H/file/lfd.cgns)
for sol in MeanFlow pitch_k0.5_Re pitch_k0.5_Im plunge_k0.5_Re plunge_k0.5_Im; do
  check "H: lfd.cgns holds $sol in both zones" "$(echo "$ll" | grep -cE "\+-$sol\$") == 2"
done

# bad files
echo "not a CGNS file" > garbage.cgns
expect_fail "missing file" "CGNS file 'missing.cgns': cannot open it \(no such file\)" "$SDEU" steady $H -grid_file missing.cgns
expect_fail "garbage file" "CGNS file 'garbage.cgns': cannot read it as CGNS" "$SDEU" grid $H -grid_file garbage.cgns
head -c 2000 H/gen/grid.cgns > truncated.cgns
expect_fail "truncated file" "CGNS file 'truncated.cgns'" "$SDEU" grid $H -grid_file truncated.cgns
finish
