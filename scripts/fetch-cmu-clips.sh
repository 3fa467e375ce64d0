#!/usr/bin/env bash
# Downloads the CMU motion-capture clips act's tests and evaluations use (the set in
# ../shared/mocap/cmu, see its SOURCES.md) into a directory, for users outside this
# project's machines. Then: cmake --preset default -DACT_MOCAP_DIR=<dir>, or export
# ACT_MOCAP_DIR=<dir> for the apps.
#
#   scripts/fetch-cmu-clips.sh [DIR]        (default DIR: ./cmu-mocap)
#   scripts/fetch-cmu-clips.sh --list       print the URLs only
#
# UNTESTED HERE: the machines this project is built on have no network access, so
# this script has never been run. The URLs follow CMU's site layout
# (http://mocap.cs.cmu.edu/subjects/<NN>/<NN>.asf and <NN>_<MM>.amc); clips that CMU
# does not publish under these names (the renamed gsimchoni copies, the BVH
# conversions) come from the public GitHub repositories SOURCES.md names. Please
# report a broken URL. CMU asks users not to crawl the database: this fetches ~45
# files once and skips the ones already present.
#
# CMU terms: free for research and commercial products, but the raw data may not be
# resold. Acknowledge: "The data used in this project was obtained from
# mocap.cs.cmu.edu. The database was created with funding from NSF EIA-0196217."
set -euo pipefail

CMU=http://mocap.cs.cmu.edu/subjects
GH=https://raw.githubusercontent.com

# file-name-here  URL
urls() {
  local s t
  # CMU's own skeleton + motion files: subject -> trials
  for s in 02:01,03 05:01,02,10,12 07:01,05 09:01,06 35:01,02,17,18 60:01 61:01 120:09,11 131:04 135:06; do
    local subj=${s%%:*}
    echo "$subj.asf $CMU/$subj/$subj.asf"
    for t in $(echo "${s#*:}" | tr ',' ' '); do echo "${subj}_$t.amc $CMU/$subj/${subj}_$t.amc"; done
  done
  # pirouette = CMU 05_11 (byte-identical, SOURCES.md), with subject 05's skeleton
  echo "pirouette.amc $CMU/05/05_11.amc"
  echo "pirouette.asf $CMU/05/05.asf"
  # lambada = CMU 55_02 (inferred in SOURCES.md; the gsimchoni copy is used here)
  local g=$GH/gsimchoni/mocap/HEAD/inst/extdata
  for f in lambada.amc lambada.asf charleston.asf charleston1.amc charleston2.amc zombie.amc zombie.asf backflip.amc backflip.asf; do
    echo "$f $g/$f"
  done
  # BVH conversions: cgspeed (B. Hahne) 131_01 as redistributed by bvh11, and the
  # retargeted MotionBuilder-template salsa clips.
  echo "131_01.bvh $GH/yuki-koyama/bvh11/HEAD/resources/131_01.bvh"
  echo "60_01_scaled.bvh $GH/beemsoft/webxr-handtracking-playground/HEAD/public/shared/bvh/60/60_01_scaled.bvh"
  echo "61_01_scaled.bvh $GH/beemsoft/webxr-handtracking-playground/HEAD/public/shared/bvh/61/61_01_scaled.bvh"
  # Raw markers (C3D): the held-out 135_02 and 85_02, as redistributed by numediart/MocapRecovery.
  for f in 135_02.c3d 85_02.c3d; do echo "$f $GH/numediart/MocapRecovery/HEAD/data/$f"; done
}

if [[ "${1:-}" == "--list" ]]; then
  urls
  exit 0
fi

dir=${1:-./cmu-mocap}
mkdir -p "$dir"
if command -v curl >/dev/null; then
  get() { curl -fsSL --retry 3 -o "$2" "$1"; }
elif command -v wget >/dev/null; then
  get() { wget -q -O "$2" "$1"; }
else
  echo "fetch-cmu-clips: need curl or wget" >&2
  exit 1
fi

failed=0
while read -r name url; do
  if [[ -s "$dir/$name" ]]; then
    echo "have    $name"
    continue
  fi
  if get "$url" "$dir/$name.part" && [[ -s "$dir/$name.part" ]]; then
    mv "$dir/$name.part" "$dir/$name"
    echo "fetched $name"
  else
    rm -f "$dir/$name.part"
    echo "FAILED  $name <- $url" >&2
    failed=$((failed + 1))
  fi
done < <(urls)

echo "clips in $dir; $failed failed. Use: cmake --preset default -DACT_MOCAP_DIR=$(cd "$dir" && pwd)"
[[ $failed -eq 0 ]]
