#!/usr/bin/env bash
# The held-out evaluation (docs/results.md, "Held out"): the shared clips in neither set
# (act_sim --set heldout: 131_01, backflip, 135_02, 85_02), on which no planning idea was tuned,
# from the ablation's five start bearings, for both planning modes and Active Track.
#   scripts/evaluate-heldout.sh [BUILD_DIR]   (needs ACT_MOCAP_DIR or ../shared/mocap/cmu)
# Writes build/eval/heldout/MODE.bB/ and prints the markdown table (per clip: the within-30
# fraction per start and its mean) and the minimum distance of each mode's flights.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
sim="$build/apps/act_sim/act_sim"
export ACT_MOCAP_DIR=${ACT_MOCAP_DIR:-$(cd ../shared/mocap/cmu && pwd)}
out="$build/eval/heldout"
mkdir -p "$out"
bearings="-45 -20 0 20 45"
for b in $bearings; do
  "$sim" --set heldout -q --no-plots --start-bearing "$b" --planning-mode paper --out "$out/paper.b$b" > /dev/null &
  "$sim" --set heldout -q --no-plots --start-bearing "$b" --planning-mode reachable --systems act --out "$out/reachable.b$b" > /dev/null
  wait
done
python3 - "$out" "$bearings" <<'PY'
import json, sys
out, bearings = sys.argv[1], [int(b) for b in sys.argv[2].split()]
def rows(mode, b):
    return json.load(open("%s/%s.b%d/summary.json" % (out, mode, b)))
def within(r):
    return 100.0 * (r["angle_histogram_15deg"][0] + r["angle_histogram_15deg"][1]) / r["frames_with_angle"]
clips = [r["clip"] for r in rows("paper", bearings[0]) if r["system"] == "act"]
print("| clip | frames | ACT, paper (per start) | mean | ACT, reachable (per start) | mean | Active Track (per start) | mean |")
print("|---|---|---|---|---|---|---|---|")
dmin = {"paper": 1e9, "reachable": 1e9}
for c in clips:
    cells, frames = [], 0
    for mode, system in (("paper", "act"), ("reachable", "act"), ("paper", "activetrack")):
        v = []
        for b in bearings:
            r = [r for r in rows(mode, b) if r["clip"] == c and r["system"] == system][0]
            v.append(within(r))
            frames = r["frames"]
            if system == "act":
                dmin[mode] = min(dmin[mode], r["min_distance_m"])
        cells.append("%s | **%.1f%%**" % (" ".join("%.1f" % x for x in v), sum(v) / len(v)))
    print("| %s | %d | %s |" % (c, frames, " | ".join(cells)))
print("\nminimum distance: paper %.2f m, reachable %.2f m" % (dmin["paper"], dmin["reachable"]))
PY
