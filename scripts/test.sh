#!/usr/bin/env bash
# Install, build and run the test suite (ctest, without the tests labelled
# "long"; `ctest --test-dir build -L long` runs those).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ctest --test-dir build -LE long --output-on-failure -j2 "$@"
