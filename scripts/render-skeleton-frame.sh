#!/usr/bin/env bash
# Renders docs/skeleton_frame.png: frame t = 11.5 s of CMU 60_01 as loaded from the ASF/AMC
# and from the retargeted BVH, through act_mocap --frame-data and docs/skeleton_frame.gp.
# Needs a build (cmake --preset default && cmake --build build --target act_mocap) and
# ACT_MOCAP_DIR (default ../shared/mocap/cmu).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${ACT_MOCAP_DIR:-../shared/mocap/cmu}
app=${ACT_MOCAP_APP:-build/apps/act_mocap/act_mocap}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$app" "$dir/60_01.amc" --frame-data "$tmp/amc.dat" --at 11.5 >/dev/null
"$app" "$dir/60_01_scaled.bvh" --frame-data "$tmp/bvh.dat" --at 11.5 >/dev/null
gnuplot -e "amc='$tmp/amc.dat'; bvh='$tmp/bvh.dat'; out='docs/skeleton_frame.png'" docs/skeleton_frame.gp
echo "wrote docs/skeleton_frame.png"
