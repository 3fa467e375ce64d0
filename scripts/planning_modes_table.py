#!/usr/bin/env python3
"""The planning-mode comparison of docs/results.md from act_sim's summary.json files.

    scripts/planning_modes_table.py PAPER/summary.json REACHABLE/summary.json

PAPER: act_sim --set slow --set fast --planning-mode paper; REACHABLE: the same with
--planning-mode reachable (both runs include Active Track, which the mode does not touch).
Per set (slow, fast, fast without the runs), pooled over frames: within 30 deg, mean angle,
RMS jerk of the flown path (pooled over path samples), framing (mean image fraction of the
subject's 1-sigma ellipse, the size; mean angle of the subject centre off the optical axis, the
centring), in frame, minimum distance, limit violations; then one row per clip."""
import json
import sys

SLOW = ["02_01", "05_01", "07_01", "07_05", "35_01", "35_02", "135_06", "120_09", "120_11", "zombie"]
FAST = ["05_02", "05_10", "05_12", "pirouette", "60_01", "61_01", "131_04", "charleston1", "charleston2",
        "lambada", "02_03", "09_01", "09_06", "35_17", "35_18"]
RUNS = ["02_03", "09_01", "09_06", "35_17", "35_18"]


def load(path):
    by = {}
    for r in json.load(open(path)):
        by.setdefault(r["system"], {})[r["clip"]] = r
    return by


def pooled(rows):
    n = sum(r["frames_with_angle"] for r in rows)
    hist = [sum(r["angle_histogram_15deg"][b] for r in rows) for b in range(6)]
    frames = sum(r["frames"] for r in rows)
    return dict(
        frames=frames,
        w30=(hist[0] + hist[1]) / n,
        mean=sum(r["mean_angle_deg"] * r["frames_with_angle"] for r in rows) / n,
        # rms_jerk is per clip over its path samples (substeps per frame): pool the squares by frames
        jerk=(sum(r["rms_jerk_mps3"] ** 2 * r["frames"] for r in rows) / frames) ** 0.5,
        size=sum(r["mean_projected_spread"] * r["frames"] for r in rows) / frames,
        centring=sum(r["mean_centring_deg"] * r["frames"] for r in rows) / frames,
        inframe=sum(r["fraction_in_frame"] * r["frames"] for r in rows) / frames,
        dmin=min(r["min_distance_m"] for r in rows),
        viol=sum(r["speed_violations"] + r["acceleration_violations"] for r in rows))


def main():
    paper, reach = load(sys.argv[1]), load(sys.argv[2])
    systems = [("ACT, paper mode", paper["act"]), ("ACT, reachable mode", reach["act"])]
    if "activetrack" in reach:
        systems.append(("Active Track", reach["activetrack"]))
    print("| set | system | frames | within 30 deg | mean angle | RMS jerk | subject size | off-centre | in frame "
          "| min distance | limit violations |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, clips in (("slow", SLOW), ("fast", FAST), ("fast without runs", [c for c in FAST if c not in RUNS])):
        for label, by in systems:
            p = pooled([by[c] for c in clips if c in by])
            print("| %s | %s | %d | **%.1f%%** | %.1f deg | %.2f m/s^3 | %.2f%% | %.1f deg | %.1f%% | %.2f m | %d |" %
                  (name, label, p["frames"], 100 * p["w30"], p["mean"], p["jerk"], 100 * p["size"], p["centring"],
                   100 * p["inframe"], p["dmin"], p["viol"]))
    print()
    print("| clip | frames | " + " | ".join(l for l, _ in systems) + " | " +
          " | ".join("%s jerk" % l.split(", ")[-1] for l, _ in systems[:2]) + " |")
    print("|---|---|" + "---|" * (len(systems) + 2))
    for c in SLOW + FAST:
        if c not in paper["act"]:
            continue
        cells = ["%.0f%%" % (100 * by[c]["fraction_within_30deg"]) for _, by in systems]
        jerks = ["%.2f" % by[c]["rms_jerk_mps3"] for _, by in systems[:2]]
        print("| %s | %d | %s | %s |" % (c, paper["act"][c]["frames"], " | ".join(cells), " | ".join(jerks)))


if __name__ == "__main__":
    main()
