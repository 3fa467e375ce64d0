#!/usr/bin/env bash
# The ablation of act's reachable planning mode (docs/results.md, "Planning modes"): each idea
# alone, all of the default ones, each default one left out, against the paper mode, on the
# slow and fast sets, from five start bearings (-45, -20, 0, 20, 45 deg: one start is one draw
# of a chaotic flight, so a single start cannot tell an idea from luck).
#   scripts/planning_ablation.sh [BUILD_DIR]   (needs ACT_MOCAP_DIR or ../shared/mocap/cmu)
# Writes build/eval/ablation/NAME.bB/{slow,fast}/ and prints the markdown table. ACT only
# (Active Track is not touched by the mode); two act_sim processes at a time.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
sim="$build/apps/act_sim/act_sim"
export ACT_MOCAP_DIR=${ACT_MOCAP_DIR:-$(cd ../shared/mocap/cmu && pwd)}
out="$build/eval/ablation"
mkdir -p "$out"
bearings="-45 -20 0 20 45"
R="--planning-mode reachable"
DEFAULT="arrival hysteresis elevation carrot step"
configs=("paper|--planning-mode paper")
for i in arrival sign hysteresis minimal-time elevation carrot step commit window; do configs+=("only $i|$R --ideas $i"); done
configs+=("default (all five)|$R")
for i in $DEFAULT; do configs+=("default without $i|$R --ideas $(echo $DEFAULT | tr ' ' '\n' | grep -v "^$i$" | paste -sd,)"); done
configs+=("default + minimal-time|$R --ideas arrival,hysteresis,elevation,carrot,step,minimal-time")
configs+=("default + sign|$R --ideas arrival,hysteresis,elevation,carrot,step,sign")
configs+=("default, no near-subject rule|$R --near-margin 0")
configs+=("default, retreat elevation all the way|$R --elevation-step 180")
names=()
for c in "${configs[@]}"; do
  label=${c%%|*}; args=${c#*|}; name=$(echo "$label" | tr ' ,()+' '_____')
  names+=("$name|$label")
  for b in $bearings; do
    d="$out/$name.b$b"
    # shellcheck disable=SC2086
    "$sim" --set slow -q --no-plots --systems act --start-bearing "$b" --out "$d/slow" $args > /dev/null &
    # shellcheck disable=SC2086
    "$sim" --set fast -q --no-plots --systems act --start-bearing "$b" --out "$d/fast" $args > /dev/null
    wait
  done
done
python3 - "$out" "$bearings" "${names[@]}" <<'PY'
import json, sys
out, bearings, names = sys.argv[1], [int(b) for b in sys.argv[2].split()], sys.argv[3:]
RUNS = {"02_03", "09_01", "09_06", "35_17", "35_18"}
def stats(rows):
    n = sum(r["frames_with_angle"] for r in rows)
    w = sum(r["angle_histogram_15deg"][0] + r["angle_histogram_15deg"][1] for r in rows)
    fr = sum(r["frames"] for r in rows)
    jerk = (sum(r["rms_jerk_mps3"] ** 2 * r["frames"] for r in rows) / fr) ** 0.5
    return 100.0 * w / n, jerk, min(r["min_distance_m"] for r in rows)
print("| configuration | slow within 30 (mean; per start) | fast | fast without runs | RMS jerk slow / fast | min distance |")
print("|---|---|---|---|---|---|")
for entry in names:
    name, label = entry.split("|", 1)
    acc = {"slow": [], "fast": [], "fnr": []}
    for b in bearings:
        for st in ("slow", "fast"):
            rows = json.load(open("%s/%s.b%d/%s/summary.json" % (out, name, b, st)))
            acc[st].append(stats(rows))
            if st == "fast":
                acc["fnr"].append(stats([r for r in rows if r["clip"] not in RUNS]))
    cell = lambda v: "%.1f%% (%s)" % (sum(x[0] for x in v) / len(v), " ".join("%.1f" % x[0] for x in v))
    mean_jerk = lambda v: sum(x[1] for x in v) / len(v)
    dmin = min(x[2] for v in acc.values() for x in v)
    print("| %s | %s | %s | %s | %.2f / %.2f | %s%.2f m%s |" % (label, cell(acc["slow"]), cell(acc["fast"]), cell(acc["fnr"]),
          mean_jerk(acc["slow"]), mean_jerk(acc["fast"]), "**" if dmin < 2 else "", dmin, "**" if dmin < 2 else ""))
PY
