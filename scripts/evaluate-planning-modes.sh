#!/usr/bin/env bash
# The planning-mode comparison of docs/results.md ("Planning modes"): ACT in the paper mode and
# in act's reachable mode, with Active Track, on the slow and fast sets from the standard start
# (the set-up of every other table there), as two processes.
#   scripts/evaluate-planning-modes.sh [BUILD_DIR]   (needs ACT_MOCAP_DIR or ../shared/mocap/cmu)
# Writes build/eval/modes/{paper,reachable}/ and prints the tables (scripts/planning_modes_table.py),
# then the ceiling (act_sim --ceiling on the reachable run; scripts/ceiling_table.py).
# The robust comparison over five start bearings is scripts/planning_ablation.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
sim="$build/apps/act_sim/act_sim"
export ACT_MOCAP_DIR=${ACT_MOCAP_DIR:-$(cd ../shared/mocap/cmu && pwd)}
out="$build/eval/modes"
mkdir -p "$out"
"$sim" --set slow --set fast -q --no-plots --out "$out/paper" --planning-mode paper > "$out/paper.txt" &
"$sim" --set slow --set fast -q --no-plots --out "$out/reachable" --planning-mode reachable --ceiling > "$out/reachable.txt"
wait
scripts/planning_modes_table.py "$out/paper/summary.json" "$out/reachable/summary.json"
echo
scripts/ceiling_table.py "$out/reachable/ceiling.csv" "$out/paper/summary.json" "$out/reachable/summary.json"
