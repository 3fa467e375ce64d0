#!/usr/bin/env python3
"""The ceiling table of docs/results.md ("What is left: the ceiling") from act_sim's outputs.

    scripts/ceiling_table.py CEILING.csv PAPER/summary.json REACHABLE/summary.json

CEILING.csv: act_sim --ceiling (act/sim/view_ceiling.hpp, view_pursuit.hpp); the summaries: the
planning-mode runs (scripts/evaluate-planning-modes.sh). Per set (slow, fast, fast without the
runs), pooled over frames, then per clip: the within-30 fraction of ACT (paper, reachable mode),
Active Track, the ideal follower of the current view (with and without the acceleration limit),
and the ceiling (the flown estimate and the upper bound)."""
import csv
import json
import sys

from planning_modes_table import FAST, RUNS, SLOW, load


def main():
    ceil = {r["clip"]: r for r in csv.DictReader(open(sys.argv[1]))}
    paper, reach = load(sys.argv[2]), load(sys.argv[3])
    cols = [("ACT, paper", lambda c: paper["act"][c]), ("ACT, reachable", lambda c: reach["act"][c]),
            ("Active Track", lambda c: reach["activetrack"][c])]
    extra = [("ideal follower", "follower_within"), ("ideal follower, no amax", "follower_unlimited_within"),
             ("ceiling (estimate)", "estimate_within"), ("ceiling (bound)", "bound_within")]
    head = [l for l, _ in cols] + [l for l, _ in extra]
    print("| set | frames | " + " | ".join(head) + " |")
    print("|---|---|" + "---|" * len(head))
    for name, clips in (("slow", SLOW), ("fast", FAST), ("fast without runs", [c for c in FAST if c not in RUNS])):
        clips = [c for c in clips if c in ceil]
        n = sum(int(ceil[c]["frames"]) for c in clips)
        cells = []
        for _, get in cols:
            w = sum(sum(get(c)["angle_histogram_15deg"][:2]) for c in clips)
            cells.append("%.1f%%" % (100 * w / n))
        for _, key in extra:
            cells.append("%.1f%%" % (100 * sum(int(ceil[c][key]) for c in clips) / n))
        print("| %s | %d | %s |" % (name, n, " | ".join(cells)))
    print()
    print("| clip | frames | " + " | ".join(head) + " |")
    print("|---|---|" + "---|" * len(head))
    for c in SLOW + FAST:
        if c not in ceil:
            continue
        n = int(ceil[c]["frames"])
        cells = ["%.0f%%" % (100 * get(c)["fraction_within_30deg"]) for _, get in cols]
        cells += ["%.0f%%" % (100 * int(ceil[c][key]) / n) for _, key in extra]
        print("| %s | %d | %s |" % (c, n, " | ".join(cells)))


if __name__ == "__main__":
    main()
