#!/usr/bin/env bash
# Bad input gives one clear message naming the problem and a non-zero exit.
source "$(dirname "$0")/lib.bash"

expect_fail "unknown option with suggestion" "unknown option -grid_nii; did you mean -grid_ni" \
  "$SDEU" grid $SMALL -grid_nii 40
expect_fail "misspelled solver option" "option -steady_ksp_typ .*did you mean -steady_ksp_type" \
  "$SDEU" steady $SMALL -steady_ksp_typ gmres
expect_fail "solver option without prefix" "use -steady_ksp_type" "$SDEU" steady $SMALL -ksp_type gmres
expect_fail "misspelled lfd option" "option -lfd_pc_factor_level .*did you mean -lfd_pc_factor_levels" \
  "$SDEU" lfd $SMALL -lfd_k_red 0.5 -output_dir o_opts -lfd_pc_factor_level 3
expect_fail "unknown ILU ordering" "-lfd_pc_factor_mat_ordering_type foo: not a cell ordering" \
  "$SDEU" lfd $SMALL -lfd_k_red 0.5 -output_dir o_opts -lfd_pc_factor_mat_ordering_type foo
expect_fail "negative ILU fill level" "-lfd_pc_factor_levels -1: the fill level of the block ILU must be 0 to 20" \
  "$SDEU" lfd $SMALL -lfd_k_red 0.5 -output_dir o_opts -lfd_pc_factor_levels -1
# (a non-flexible Krylov method under the float block ILU, which stalls near
# 1e-6, is no longer an error: the ILU is factored again in double,
# tests/cli/lfd_ilu_fallback.sh)
# not bad input: a case file's ILU levels do not apply once -lfd_pc_type lu is chosen
printf -- '-lfd_pc_factor_levels 3\n' > ilu.opts
if out=$("$SDEU" lfd ilu.opts $SMALL -lfd_k_red 0.5 -output_dir o_opts -lfd_pc_type lu 2>&1) &&
   echo "$out" | grep -q "note: -lfd_pc_factor_levels 3 does not apply to the lfd solver chosen"; then
  echo "ok   case-file ILU option under a direct solver: a note, exit 0"
else
  echo "FAIL case-file ILU option under a direct solver"; echo "$out" | tail -5; failures=$((failures + 1))
fi
expect_fail "unknown command" "unknown command 'stedy'" "$SDEU" stedy
expect_fail "missing case file" "cannot read case file 'nothere.opts'" "$SDEU" grid nothere.opts
printf -- '-grid_ni 40\ngrid_nj 20\n' > malformed.opts
expect_fail "malformed case file" "malformed.opts" "$SDEU" grid malformed.opts
expect_fail "Mach zero" "option -mach = 0 is out of range" "$SDEU" steady $SMALL -mach 0
expect_fail "Mach negative" "option -mach = -0.5 is out of range" "$SDEU" steady $SMALL -mach -0.5
expect_fail "Mach NaN" "option -mach: 'nan' is not a finite number" "$SDEU" steady $SMALL -mach nan
expect_fail "alpha not a number" "option -alpha: '1.2x' is not a number" "$SDEU" steady $SMALL -alpha 1.2x
expect_fail "pitch axis out of range" "option -pitch_axis = 7 is out of range" "$SDEU" lfd $SMALL -pitch_axis 7
expect_fail "zero reference chord" "option -ref_chord = 0 is out of range" "$SDEU" steady $SMALL -ref_chord 0
expect_fail "negative reference area" "option -ref_area = -2 is out of range" "$SDEU" steady $SMALL -ref_area -2
expect_fail "negative k_red" "option -lfd_k_red: -0.1 is out of range" "$SDEU" lfd $SMALL -lfd_k_red 0.1,-0.1
expect_fail "unknown mode" "unknown motion mode 'twist'" "$SDEU" lfd $SMALL -lfd_modes pitch,twist -output_dir o1
# grid-file errors name the file and the problem in user terms, no function of ours
no_internal_names() { # NAME CMD...: the error message names no function of sdeu
  local name="$1" out
  shift
  out=$("$@" 2>&1) || true
  if echo "$out" | grep -Eq "read_plot3d|write_plot3d|check_grid|make_grid"; then
    echo "FAIL $name: internal name in the message:"; echo "$out" | tail -3; failures=$((failures + 1))
  else
    echo "ok   $name: no internal names"
  fi
}
expect_fail "missing grid file" "cannot open grid file 'nofile.xyz': No such file" "$SDEU" grid -grid_file nofile.xyz
no_internal_names "missing grid file" "$SDEU" grid -grid_file nofile.xyz
printf '1\n3 3\n0 1 2 0 1 2 0 1 x\n' > bad.xyz
expect_fail "malformed grid file" "grid file 'bad.xyz': token #12 \('x', line 3\) is not a number" \
  "$SDEU" grid -grid_file bad.xyz
no_internal_names "malformed grid file" "$SDEU" grid -grid_file bad.xyz
printf '1\n3 3\n0 1 2 0 1 2 0 1\n' > short.xyz
expect_fail "truncated grid file" "grid file 'short.xyz': 11 numbers do not fit a formatted Plot3D grid; multi-block 2D .* needs 21 numbers .10 too few: file truncated" \
  "$SDEU" grid -grid_file short.xyz
# a grid with an inverted cell: block 0 cell (1,1) folded
python3 - <<'PY'
ni, nj = 4, 4
xs = [[float(i) for i in range(ni)] for j in range(nj)]
ys = [[float(j) for i in range(ni)] for j in range(nj)]
xs[1][1], xs[1][2] = 2.6, 0.4   # swap two nodes: negative / bow-tie cells
with open("inverted.xyz", "w") as f:
    f.write("1\n%d %d\n" % (ni, nj))
    f.write(" ".join(str(xs[j][i]) for j in range(nj) for i in range(ni)) + "\n")
    f.write(" ".join(str(ys[j][i]) for j in range(nj) for i in range(ni)) + "\n")
PY
expect_fail "inverted cell" "grid file 'inverted.xyz': invalid grid: block 0.*cell \([0-9],[0-9]\)" "$SDEU" grid -grid_file inverted.xyz
no_internal_names "inverted cell" "$SDEU" grid -grid_file inverted.xyz
expect_fail "unwritable output directory" "output directory" "$SDEU" grid $SMALL -output_dir /dev/null/out
expect_fail "bad choice" "option -lfd_reuse: 'always' is not one of none, frequency, sweep" "$SDEU" lfd $SMALL -lfd_reuse always

# a steady solve that does not converge: non-zero exit, partial results
# marked, the earlier good results left as they were
expect_ok "good steady solve" "$SDEU" steady $SMALL -output_dir keep
cp keep/steady.json good.json
expect_fail "non-convergence" "did not converge" "$SDEU" steady $SMALL -output_dir keep -steady_max_it 2
check "earlier steady.json untouched" "open('keep/steady.json').read() == open('good.json').read()"
check "partial results marked" "__import__('json').load(open('keep/steady.unconverged.json'))['converged'] == False"
# the frequency domain refuses a state of another flow
expect_fail "state of another flow" "steady state keep/steady.state .*-mach is 1.4 in the state file, 1.5 in this run" \
  "$SDEU" lfd $SMALL -mach 1.5 -output_dir keep
# a restart state with an unphysical cell (negative energy): the solve stops at
# once and names the cell; a NaN in the state file is refused when read
python3 - <<'PY'
lines = open("keep/steady.state").read().split("\n")
k = lines.index("data") + 8
v = lines[k].split(); v[-1] = "-1.0"; lines[k] = " ".join(v)
open("negative.state", "w").write("\n".join(lines))
v = lines[k].split(); v[0] = "nan"; lines[k] = " ".join(v)
open("nan.state", "w").write("\n".join(lines))
PY
expect_fail "unphysical restart state" "not physical in cell 7 .block 0, i 7, j 0" "$SDEU" steady $SMALL -output_dir r1 -steady_restart negative.state
expect_fail "NaN in a state file" "nan.state" "$SDEU" steady $SMALL -output_dir r2 -steady_restart nan.state

# an interrupted run leaves no truncated result file and the earlier results intact
"$SDEU" steady -grid_airfoil naca0012 -grid_ni 320 -grid_nj 64 -grid_ni_wake 40 -quiet -output_dir keep2 -steady_max_it 3 > /dev/null 2>&1
cp keep2/steady.unconverged.json before.json
("$SDEU" steady -grid_airfoil naca0012 -grid_ni 320 -grid_nj 64 -grid_ni_wake 40 -quiet -output_dir keep2 -steady_max_it 50 > /dev/null 2>&1 &)
sleep 2
pkill -9 -f "sdeu-real steady -grid_airfoil naca0012 -grid_ni 320" || true
sleep 0.5
check "interrupted run: earlier partial results intact" "open('keep2/steady.unconverged.json').read() == open('before.json').read()"
check "interrupted run: every JSON file parses" "all(__import__('json').load(open('keep2/' + f)) is not None for f in __import__('os').listdir('keep2') if f.endswith('.json'))"
finish
