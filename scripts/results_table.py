#!/usr/bin/env python3
"""Markdown tables from act_sim's summary.json files (docs/results.md).

    scripts/results_table.py build/eval/paper/summary.json [--sets]

Per set (slow / fast, from act::mocap's clip lists), pooled over the frames of its clips:
the fraction within 30 deg of the best view, the mean angle, in-frame fraction, minimum
distance, violations; then one row per clip."""
import json
import sys

SLOW = ["02_01", "05_01", "07_01", "07_05", "35_01", "35_02", "135_06", "120_09", "120_11", "zombie"]
FAST = ["05_02", "05_10", "05_12", "pirouette", "60_01", "61_01", "131_04", "charleston1", "charleston2",
        "lambada", "02_03", "09_01", "09_06", "35_17", "35_18"]
RUNS = ["02_03", "09_01", "09_06", "35_17", "35_18"]
NAME = {"act": "ACT", "activetrack": "Active Track"}


def pooled(rows):
    n = sum(r["frames_with_angle"] for r in rows)
    hist = [sum(r["angle_histogram_15deg"][b] for r in rows) for b in range(6)]
    frames = sum(r["frames"] for r in rows)
    w30 = (hist[0] + hist[1]) / n if n else float("nan")
    mean = sum(r["mean_angle_deg"] * r["frames_with_angle"] for r in rows if r["mean_angle_deg"] is not None) / n
    inframe = sum(r["fraction_in_frame"] * r["frames"] for r in rows) / frames
    return dict(frames=frames, w30=w30, mean=mean, inframe=inframe, hist=[h / n for h in hist],
                dmin=min(r["min_distance_m"] for r in rows),
                viol=sum(r["speed_violations"] + r["acceleration_violations"] for r in rows))


def main():
    data = json.load(open(sys.argv[1]))
    by = {}
    for r in data:
        by.setdefault(r["system"], {})[r["clip"]] = r
    systems = [s for s in ("act", "activetrack") if s in by]
    print("| set | system | frames | within 30 deg | mean angle | 0-15 | 15-30 | 30-45 | 45-60 | 60-75 | 75-90 "
          "| in frame | min distance | limit violations |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, clips in (("slow", SLOW), ("fast", FAST), ("fast without runs", [c for c in FAST if c not in RUNS])):
        for s in systems:
            rows = [by[s][c] for c in clips if c in by[s]]
            if not rows:
                continue
            p = pooled(rows)
            h = " | ".join("%.2f" % x for x in p["hist"])
            print("| %s | %s | %d | **%.1f%%** | %.1f deg | %s | %.1f%% | %.2f m | %d |" %
                  (name, NAME[s], p["frames"], 100 * p["w30"], p["mean"], h, 100 * p["inframe"], p["dmin"], p["viol"]))
    print()
    print("| clip | frames | " + " | ".join("%s within 30 | %s min dist" % (NAME[s], NAME[s]) for s in systems) + " |")
    print("|---|---|" + "---|---|" * len(systems))
    for c in SLOW + FAST:
        if c not in by[systems[0]]:
            continue
        cells = []
        for s in systems:
            r = by[s][c]
            w = r["fraction_within_30deg"]
            cells.append("%.0f%% | %.2f m" % (100 * w if w is not None else float("nan"), r["min_distance_m"]))
        print("| %s | %d | %s |" % (c, by[systems[0]][c]["frames"], " | ".join(cells)))


if __name__ == "__main__":
    main()
