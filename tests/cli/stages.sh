#!/usr/bin/env bash
# What the sub-commands promise each other and the user (a few seconds on the
# small supersonic H-grid):
#  * unsteady, like lfd, computes the steady state first when it is missing;
#  * an output directory that cannot be written stops every sub-command
#    before any solve (not after it, losing the solve);
#  * an option of another sub-command on the command line is an error naming
#    the sub-command it belongs to; in a case file it is accepted (a case
#    file serves all sub-commands);
#  * lfd and unsteady refuse a steady state of another flow or scheme, naming
#    the option that differs and both values.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
UNSTEADY="-unsteady_periods 1 -unsteady_steps_per_period 8 -unsteady_amplitude 0.01 -unsteady_k_red 0.5"

# --- unsteady without a state: the steady solve runs first
expect_ok "unsteady without a steady state" "$SDEU" unsteady $SMALL $UNSTEADY -output_dir u1
check "unsteady: the steady state it computed" "__import__('os').path.exists('u1/steady.state')"
check "unsteady: its results" "__import__('json').load(open('u1/unsteady.json'))['steps_per_period'] == 8"
# the state it made is the one steady makes: the same loads
expect_ok "steady alone" "$SDEU" steady $SMALL -output_dir s1
check "unsteady's steady solve = sdeu steady" \
  "abs(__import__('json').load(open('u1/steady.json'))['CL'] - __import__('json').load(open('s1/steady.json'))['CL']) < 1e-12"
expect_fail "unsteady without a state, -lfd_steady_command false" "steady state u2/steady.state is missing" \
  "$SDEU" unsteady $SMALL $UNSTEADY -output_dir u2 -lfd_steady_command false

# --- an unwritable output directory: found before the solve, for every
# sub-command. On this 32000-cell NACA 0012 grid, making the grid takes
# seconds and the steady solve much longer; the check takes no more than
# starting the program (about a second).
printf 'not a directory\n' > afile
BIG="-grid_airfoil naca0012 -grid_ni 400 -grid_ni_wake 40 -grid_nj 80"
expect_fail "grid: unwritable -output_dir" "output directory 'afile/out'" "$SDEU" grid $BIG -output_dir afile/out
for cmd in steady lfd unsteady run; do
  fails_within "$cmd: unwritable -output_dir, before the solve" 6 "output directory 'afile/out'" \
    "$SDEU" $cmd $BIG -output_dir afile/out
done
check "nothing solved, nothing written" "not __import__('os').path.exists('out')"

# --- options of another sub-command: on the command line an error naming it ...
expect_fail "lfd given an unsteady option" "option -unsteady_k_red is an option of sdeu unsteady; sdeu lfd does not use it" \
  "$SDEU" lfd $SMALL -output_dir s1 -unsteady_k_red 0.5
expect_fail "unsteady given an lfd option" "option -lfd_k_red is an option of sdeu lfd and run; sdeu unsteady does not use it" \
  "$SDEU" unsteady $SMALL $UNSTEADY -output_dir s1 -lfd_k_red 0.5
expect_fail "steady given an lfd option" "option -lfd_modes is an option of sdeu lfd and run; sdeu steady" \
  "$SDEU" steady $SMALL -output_dir s1 -lfd_modes plunge
expect_fail "run given an unsteady option" "option -unsteady_mode is an option of sdeu unsteady; sdeu run" \
  "$SDEU" run $SMALL -output_dir s1 -unsteady_mode plunge
expect_fail "lfd given an unsteady solver option" "option -unsteady_ksp_type is for the solver of sdeu unsteady; sdeu lfd" \
  "$SDEU" lfd $SMALL -output_dir s1 -unsteady_ksp_type gmres
expect_fail "grid given a steady option" "option -steady_max_it is an option of sdeu steady and run; sdeu grid" \
  "$SDEU" grid $SMALL -output_dir s1 -steady_max_it 3
# ... while the options a stage of the command uses are accepted: lfd and
# unsteady pass the steady options to the steady solve they run
expect_ok "lfd runs its steady solve with -steady_max_it" "$SDEU" lfd $SMALL -lfd_k_red 0.5 -output_dir l1 -lfd_write_vtk 0 \
  -steady_max_it 40 -steady_write_vtk 0
# ... and in a case file every sub-command's options are accepted
printf -- '-unsteady_k_red 0.5\n-unsteady_mode plunge\n-lfd_k_red 0.5\n-steady_max_it 40\n' > all.opts
expect_ok "case file with options of all sub-commands: lfd" "$SDEU" lfd all.opts $SMALL -output_dir s1 -lfd_write_vtk 0
expect_ok "case file with options of all sub-commands: grid" "$SDEU" grid all.opts $SMALL -output_dir s1

# --- a steady state of another scheme: refused, naming the field and both
# values (every field's message: test_output_files; here lfd and unsteady
# are shown to check)
expect_fail "lfd about a state of another limiter" "-muscl_limiter_k is 1 in the state file, 2 in this run" \
  "$SDEU" lfd $SMALL -output_dir s1 -lfd_k_red 0.5 -muscl_limiter_k 2
# (the point vortex is a subsonic correction: a small subsonic C-grid for it)
SUBSONIC="-grid_airfoil naca0012 -grid_ni 60 -grid_ni_wake 8 -grid_nj 12 -mach 0.5 -alpha 1 -quiet"
expect_ok "steady without the far-field vortex" "$SDEU" steady $SUBSONIC -output_dir v0 -steady_write_vtk 0
expect_fail "lfd about a state without the far-field vortex" "-farfield_vortex is false in the state file, true in this run" \
  "$SDEU" lfd $SUBSONIC -output_dir v0 -lfd_k_red 0.5 -farfield_vortex true
expect_fail "the far-field vortex in a supersonic stream" "point-vortex far field needs a subsonic free stream" \
  "$SDEU" steady $SMALL -output_dir s2 -farfield_vortex true
expect_fail "unsteady from a state of another gamma" "-gamma is 1.4 in the state file, 1.3 in this run" \
  "$SDEU" unsteady $SMALL $UNSTEADY -output_dir s1 -gamma 1.3
# a state file of format 1 (no scheme recorded) is refused with a clear message
mkdir -p old
sed -e 's/^format = sdeu-state 2/format = sdeu-state 1/' -e '/^muscl_order = /d' -e '/^limiter_k = /d' \
  -e '/^entropy_fix = /d' -e '/^farfield_vortex = /d' s1/steady.state > old/steady.state
expect_fail "lfd about a format-1 state" "format 1 .an older sdeu., which does not record the scheme" \
  "$SDEU" lfd $SMALL -output_dir old -lfd_k_red 0.5
# ... but a restart may start from it
expect_ok "steady restart from a format-1 state" "$SDEU" steady $SMALL -output_dir r1 -steady_restart old/steady.state
finish
