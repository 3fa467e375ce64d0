#!/usr/bin/env bash
# The paper's camera-planning evaluation (Sec. VI.B, Fig. 11 and 12) on the shared CMU clips:
# ACT vs the Active Track baseline, slow and fast sets, then the figures copied into docs/.
#   scripts/evaluate.sh [BUILD_DIR]      (default build/; needs ACT_MOCAP_DIR or ../shared/mocap/cmu)
# Writes build/eval/{paper,stereo,side,pan,noretreat,stereo_fb,noescape,stereo_noescape,face,stereo_face,135_06}/ (CSVs, JSON, plots) and docs/images/results-*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
sim="$build/apps/act_sim/act_sim"
export ACT_MOCAP_DIR=${ACT_MOCAP_DIR:-$(cd ../shared/mocap/cmu && pwd)}
out="$build/eval"
mkdir -p docs/images "$out"

# 1. The paper's set-up: perfect perception (MoCap truth), the paper's parameters, start
#    4 m in front of the subject and 1.5 m above its centre.
"$sim" --set slow --set fast --out "$out/paper" -q | tee "$out/paper.txt"
# 2. The same with the stereo-like perception noise (refinement issue's model).
"$sim" --set slow --set fast --out "$out/stereo" --perception stereo -q | tee "$out/stereo.txt"
# 3. Start beside the subject (90 deg from its front) instead of in front: the runs no
#    longer run into the drone.
"$sim" --set slow --set fast --out "$out/side" --start-bearing 90 -q | tee "$out/side.txt"
# 4. A 3-axis gimbal that pans to the subject (the angle metric is unchanged: it depends on
#    the camera position only; "in frame" is what changes).
"$sim" --set slow --set fast --out "$out/pan" --gimbal-pan -q --no-plots | tee "$out/pan.txt"
# 5. The paper's literal "do not move the camera" when a segment is rejected (no retreat).
"$sim" --set slow --set fast --out "$out/noretreat" --retreat false -q --no-plots | tee "$out/noretreat.txt"
# 6. Stereo perception with the planner's fallbacks (free end, then brake) after the retreat.
"$sim" --set slow --set fast --out "$out/stereo_fb" --perception stereo --fallback both -q --no-plots | tee "$out/stereo_fb.txt"
# 8. Without act's look-ahead escape (the paper's per-segment safety check only), perfect and stereo perception.
"$sim" --set slow --set fast --out "$out/noescape" --escape false -q --no-plots | tee "$out/noescape.txt"
"$sim" --set slow --set fast --out "$out/stereo_noescape" --perception stereo --escape false -q --no-plots | tee "$out/stereo_noescape.txt"
# 9. ACT's body facing the subject (yaw on its own time), perfect and stereo perception.
"$sim" --set slow --set fast --out "$out/face" --heading face-subject -q --no-plots | tee "$out/face.txt"
"$sim" --set slow --set fast --out "$out/stereo_face" --perception stereo --heading face-subject -q | tee "$out/stereo_face.txt"
# 7. Footage and top view of the tai chi stand-in (135_06, the paper's Fig. 12 / 13 clip).
"$sim" --clip 135_06 --video --gimbal-pan --out "$out/135_06" -q | tee "$out/135_06.txt"

cp "$out/paper/fig11.png" docs/images/results-fig11.png
cp "$out/stereo/fig11.png" docs/images/results-fig11-stereo.png
cp "$out/135_06/135_06/fig12.png" docs/images/results-fig12-135_06.png
cp "$out/135_06/135_06/still.png" docs/images/results-still-135_06.png
echo "evaluate.sh: figures in docs/images/results-*.png, tables in $out/*.txt"
