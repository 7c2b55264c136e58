#!/usr/bin/env bash
# CPU per second of data and accuracy of the default and low-cpu profiles on
# rendered images (issue 21, docs/config.md "Profiles"): renders the figure-8
# of benchmark/figure8.yaml for each seed (about 10 min per seed on one
# core), removes the simulator's tracks.csv so that the frontend runs on the
# images, and runs both profiles pinned to one core. Not part of ctest.
#
#   benchmark/profile_cpu.sh OUT [SKIDVIO] [SEEDS...]   (default build/bin/skidvio, seeds 3 4)
set -euo pipefail
out=${1:?usage: benchmark/profile_cpu.sh OUT [SKIDVIO] [SEEDS...]}
skidvio=${2:-build/bin/skidvio}
shift $(($# >= 2 ? 2 : 1))
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(3 4)
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
printf '| seed | profile | CPU ms/s | decode | tracking | estimator | keyframes | final drift %% | ATE pos-yaw (m) |\n'
printf '| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n'
for seed in "${seeds[@]}"; do
  data="$out/figure8-$seed"
  if [ ! -f "$data/cam0/data.csv" ]; then
    "$skidvio" simulate --scenario-file "$here/figure8.yaml" --seed "$seed" --render --out "$data" --force \
      > "$out/simulate-$seed.log" 2>&1
  fi
  rm -f "$data/cam0/tracks.csv"
  for profile in default low-cpu; do
    run="$out/run-$seed-$profile"
    taskset -c 0 "$skidvio" run --dataset "$data" --camera images --profile "$profile" --out "$run" --force --quiet \
      > /dev/null
    /usr/bin/python3 - "$run" "$seed" "$profile" <<'PY'
import json, re, sys
run, seed, profile = sys.argv[1:]
report = json.load(open(run + '/report.json'))
text = open(run + '/report.md').read()
duration = report['estimate']['duration_s']
def seconds(label):
    return float(re.search(r'\| ' + re.escape(label) + r' \| ([0-9.]+) s', text).group(1))
per_s = lambda s: 1000.0 * s / duration
keyframes = re.search(r'\| keyframes \| ([0-9]+)', text).group(1)
print('| %s | %s | %.1f | %.1f | %.1f | %.1f | %s | %.3f | %.3f |' % (
    seed, profile, per_s(seconds("CPU (the run's thread)")), per_s(seconds('image read + decode (CPU)')),
    per_s(seconds('frontend tracking (CPU)')), per_s(seconds('estimator (keyframe stages)')), keyframes,
    report['final_drift_m']['percent_of_length'], report['ate']['translation_m']['rmse']))
PY
  done
done
