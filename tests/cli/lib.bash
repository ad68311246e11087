# Shared by the command-line tests: $SDEU (the sdeu program), $SRC (source
# tree), a scratch directory, and helpers that check exit codes and messages.
set -u
SDEU="$1"
SRC="$2"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
failures=0

# expect_fail NAME PATTERN CMD...: the command must exit non-zero and print PATTERN (extended regex)
expect_fail() {
  local name="$1" pattern="$2"
  shift 2
  local out rc=0
  out=$("$@" 2>&1) || rc=$? # (safe under set -e)
  if [ $rc -eq 0 ]; then
    echo "FAIL $name: exit 0, expected failure"; echo "$out" | tail -5; failures=$((failures + 1))
  elif ! echo "$out" | grep -Eq -- "$pattern"; then
    echo "FAIL $name: message does not match '$pattern':"; echo "$out" | tail -5; failures=$((failures + 1))
  else
    echo "ok   $name: $(echo "$out" | grep -E -- "$pattern" | head -1)"
  fi
}

expect_ok() {
  local name="$1"
  shift
  local out
  if ! out=$("$@" 2>&1); then
    echo "FAIL $name: non-zero exit"; echo "$out" | tail -10; failures=$((failures + 1))
  else
    echo "ok   $name"
  fi
}

# json FILE EXPR: evaluate a Python expression on the parsed JSON `j`
json() { python3 -c "import json,sys; j=json.load(open('$1')); print($2)"; }

# check NAME PYTHON-CONDITION: a condition in Python that must hold
check() {
  local name="$1" cond="$2"
  if python3 -c "import sys; sys.exit(0 if ($cond) else 1)"; then echo "ok   $name"; else echo "FAIL $name: $cond"; failures=$((failures + 1)); fi
}

# fails_within NAME SECONDS PATTERN CMD...: like expect_fail, but also within SECONDS
# of wall time (a check that must come before the solve, not after it)
fails_within() {
  local name="$1" seconds="$2" pattern="$3"
  shift 3
  local t0 t1 before=$failures
  t0=$(date +%s.%N)
  expect_fail "$name" "$pattern" "$@"
  t1=$(date +%s.%N)
  if [ $failures -eq $before ] && ! python3 -c "import sys; sys.exit(0 if $t1 - $t0 < $seconds else 1)"; then
    echo "FAIL $name: took $(python3 -c "print('%.1f' % ($t1 - $t0))") s, more than $seconds s"; failures=$((failures + 1))
  fi
}

finish() {
  if [ $failures -ne 0 ]; then echo "$failures failed"; exit 1; fi
  echo "all passed"
}

# a small, fast case: the supersonic H-grid, coarse
SMALL="-grid_airfoil parabolic:0.03 -grid_ni 60 -grid_ni_airfoil 30 -grid_nj 16 -mach 1.4 -quiet"
