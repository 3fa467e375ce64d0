#!/usr/bin/env bash
# The onboard loop's real-time figures in closed loop with the simulated vehicle on loopback:
# setpoint interval p50 / p99 / max (jitter of the 50 Hz stream, at act_onboard and at the
# vehicle), CPU use of act_onboard (its whole process, as a fraction of one core), and the
# setpoint rate the vehicle received.
#   scripts/onboard_loop_stats.sh [CLIP] [BUILD_DIR]      (default 135_06, build/; needs ACT_MOCAP_DIR or ../shared)
set -euo pipefail
cd "$(dirname "$0")/.."
clip=${1:-135_06}
build=${2:-build}
export ACT_MOCAP_DIR=${ACT_MOCAP_DIR:-$(cd ../shared/mocap/cmu && pwd)}
out=$build/onboard_stats/$clip
rm -rf "$out" && mkdir -p "$out"
port=14690
"$build/apps/act_vehicle_sim/act_vehicle_sim" --mavlink udpout:127.0.0.1:$port --start-airborne 2.4 --duration 45 \
  --truth-log "$out/truth.csv" --summary "$out/vehicle.json" --quiet &
vehicle=$!
"$build/apps/act_onboard/act_onboard" --mavlink udpin:127.0.0.1:$port --subject-clip "$clip" --handover request \
  --log "$out" --status none
kill -INT $vehicle 2>/dev/null || true
wait $vehicle || true
python3 - "$out" <<'PY'
import csv, json, sys
out = sys.argv[1]
s = json.load(open(f"{out}/summary.json"))
rows = [r for r in csv.DictReader(open(f"{out}/truth.csv")) if r["offboard"] == "1"]
ages = sorted(float(r["setpoint_age_s"]) for r in rows)
span = (float(rows[-1]["time_boot_ms"]) - float(rows[0]["time_boot_ms"])) / 1000
rate = (float(rows[-1]["setpoints_received"]) - float(rows[0]["setpoints_received"])) / span
print(f"act_onboard: setpoint interval p50 {1e3*s['setpoint_interval_p50_s']:.1f} ms, p99 {1e3*s['setpoint_interval_p99_s']:.1f} ms, "
      f"max {1e3*s['setpoint_interval_max_s']:.1f} ms; CPU {s['cpu_time_s']:.2f} s in {s['run_time_s']:.1f} s "
      f"= {100*s['cpu_fraction_of_one_core']:.1f} % of one core (control loop SCHED_FIFO: {s['control_loop_realtime']})")
print(f"vehicle: {rate:.1f} setpoints/s in OFFBOARD over {span:.1f} s; age of the last setpoint p99 "
      f"{1e3*ages[int(0.99*(len(ages)-1))]:.1f} ms, max {1e3*ages[-1]:.1f} ms")
print(f"filming: within 30 deg {100*s['within30_telemetry']:.1f} %, min distance {s['min_distance_telemetry_m']:.2f} m (telemetry)")
PY
