#!/usr/bin/env bash
# Reproduces docs/refinement.md: the Fig. 3 / Fig. 8 tables and plots of skeleton refinement.
# Usage: scripts/refinement_eval.sh [build-dir]   (clips from $ACT_MOCAP_DIR or ../shared/mocap/cmu)
# Raw samples stay in <build-dir>/refinement_eval; tables and PNGs go to docs/refinement.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
clips="${ACT_MOCAP_DIR:-$here/../shared/mocap/cmu}"
data="$build/refinement_eval"
docs="$here/docs/refinement"
cmake --build "$build" --target act_refine_eval
mkdir -p "$data" "$docs"
"$build/apps/act_refine_eval/act_refine_eval" --clips "$clips" --out "$data" > "$data/eval.log"
cp "$data/results.md" "$data/fig3_summary.csv" "$data/fig8_summary.csv" "$docs/"
gnuplot -e "dir='$data'; png='$docs'" "$docs/plots.gp"
echo "tables: $docs/results.md, plots: $docs/*.png"
