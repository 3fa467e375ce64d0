#!/usr/bin/env bash
# Installs act's dependencies (scripts/install-deps.sh), configures with the default preset
# (Release, tests, apps, examples, benchmarks) into build/ and builds everything, or only the
# targets given with --target (the README's first command builds just the simulator).
#   scripts/build.sh [--target NAME]... [configure arguments, e.g. -DACT_MOCAP_DIR=/path/to/cmu]
set -euo pipefail
cd "$(dirname "$0")/.."
targets=()
configure=()
while [ $# -gt 0 ]; do
  case "$1" in
    --target) [ $# -ge 2 ] || { echo "build.sh: --target needs a name" >&2; exit 1; }; targets+=(--target "$2"); shift 2 ;;
    --target=*) targets+=(--target "${1#--target=}"); shift ;;
    *) configure+=("$1"); shift ;;
  esac
done
bash scripts/install-deps.sh
cmake --preset default "${configure[@]}"
cmake --build --preset default "${targets[@]}"
