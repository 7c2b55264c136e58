#!/usr/bin/env bash
# The filter-and-BA study of docs/ba.md (issue 19): 20 seeds each of short,
# hills, terrain-tour and paper-loop from the paper's bad xi offsets with the
# simulator's tracks, then seed 1 of paper-loop from rendered images. Each
# scenario's montecarlo.md ends with the filter-and-BA table. About 1.5 h on
# two cores (session 17: short 4 min, hills and terrain-tour 14 each, paper-loop
# about 30, the render 18 and its two runs 8); not part of ctest.
#
#   benchmark/ba_study.sh OUT [SKIDVIO]     (SKIDVIO: default build/bin/skidvio)
set -euo pipefail
out=${1:?usage: benchmark/ba_study.sh OUT [SKIDVIO]}
skidvio=${2:-build/bin/skidvio}
offset=0.08,0.14,-0.10,0.2,0.2
mkdir -p "$out"
for scenario in short hills terrain-tour paper-loop; do
  "$skidvio" montecarlo --scenario "$scenario" --seeds 20 --first-seed 1 --variants xi,ba-xi \
    --xi-init-offset "$offset" --out "$out/$scenario" --jobs 2 > "$out/$scenario.log" 2>&1
  echo "ba_study: $scenario done ($(date +%T))"
done
# Rendered images: the frontend instead of tracks.csv (removed so that the
# camera input is the images).
data="$out/paper-loop-1-images/data"
"$skidvio" simulate --scenario paper-loop --seed 1 --render --out "$data" --force > "$out/render.log" 2>&1
rm -f "$data/cam0/tracks.csv"
for estimator in filter ba; do
  "$skidvio" run --dataset "$data" --estimator "$estimator" --camera images --xi-init-offset "$offset" \
    --out "$out/paper-loop-1-images/$estimator" --quiet > /dev/null
done
echo "ba_study: paper-loop seed 1 from images done ($(date +%T))"
