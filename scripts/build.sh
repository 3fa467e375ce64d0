#!/usr/bin/env bash
# Installs act's dependencies (scripts/install-deps.sh) and builds everything with the
# default preset (Release, tests, apps, examples, benchmarks) into build/.
# Extra arguments go to the configure step, e.g. -DACT_MOCAP_DIR=/path/to/cmu.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset default "$@"
cmake --build --preset default
