#!/usr/bin/env bash
# The noisy-IMU test bed of docs/robots.md "Session 16": the built-in robot
# with all four IMU noise densities at 25x, on paper-loop seeds 1-4 (camera
# tracks, the default wheel noise), the true xi's random walk off. Prints, per
# variant, the mean xi error after 50 s over the four seeds and the path's
# scale (sum of |displacement| over 5 s windows, estimate over truth). About
# 3 s per run on two cores; not part of ctest.
#
#   benchmark/noisy_imu_bias.sh OUT [SKIDVIO]     (SKIDVIO: default build/bin/skidvio;
#                                                  PYTHON: default python3)
set -euo pipefail
out=${1:?usage: benchmark/noisy_imu_bias.sh OUT [SKIDVIO]}
skidvio=$(realpath "${2:-build/bin/skidvio}")
root=$(cd "$(dirname "$0")/.." && pwd)
python=${PYTHON:-python3}  # needs numpy (python3-numpy, which python3-matplotlib of scripts/setup.sh brings)
seeds="1 2 3 4"
mkdir -p "$out"

# bed NAME FACTOR WHEEL_DENSITY: a robot config and four datasets.
bed() {
  local dir="$out/$1"
  mkdir -p "$dir"
  "$python" - "$root/config/sim_robot.yaml" "$dir/robot.yaml" "$2" "$3" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
def edit(key, value_of):  # the key's number on its line, the comment kept
    global text
    text, n = re.subn(rf'^(\s+{key}:\s*)([0-9.eE+-]+)', lambda m: m.group(1) + repr(value_of(float(m.group(2)))),
                      text, flags=re.M)
    assert n == 1, key
for k in ['gyroscope_noise_density', 'gyroscope_random_walk', 'accelerometer_noise_density', 'accelerometer_random_walk']:
    edit(k, lambda v: v * float(sys.argv[3]))
edit('speed_noise_density', lambda v: float(sys.argv[4]))
open(sys.argv[2], 'w').write(text)
PY
  printf 'scenario: paper-loop\nxi:\n  random_walk: false\n' > "$dir/scenario.yaml"
  for s in $seeds; do
    "$skidvio" simulate --scenario paper-loop --scenario-file "$dir/scenario.yaml" --seed "$s" \
      --config "$dir/robot.yaml" --out "$dir/data$s" --force > "$dir/simulate$s.log" 2>&1 &
  done
  wait
}

# variant BED TAG [run options...]: the four runs, then one summary line.
variant() {
  local dir="$out/$1" tag=$2
  shift 2
  for s in $seeds; do
    "$skidvio" run --dataset "$dir/data$s" --config "$dir/robot.yaml" --out "$dir/$tag$s" --quiet --force "$@" \
      > "$dir/$tag$s.log" 2>&1 &
    if (( $(jobs -r | wc -l) >= 2 )); then wait -n; fi
  done
  wait
  "$python" - "$dir" "$tag" $seeds <<'PY'
import sys, glob, numpy as np
d, tag, seeds = sys.argv[1], sys.argv[2], sys.argv[3:]
errs, scales = [], []
for s in seeds:
    e = np.loadtxt(f'{d}/{tag}{s}/xi.csv', delimiter=',', comments='#')
    t = np.loadtxt(f'{d}/data{s}/truth/xi.csv', delimiter=',', comments='#')
    te, tt = e[:, 0] * 1e-9, t[:, 0] * 1e-9
    m = te > te[0] + 50.0
    truth = np.stack([np.interp(te[m], tt, t[:, 1 + i]) for i in range(5)], 1)
    errs.append((e[m, 1:6] - truth).mean(0))
    p = np.loadtxt(f'{d}/{tag}{s}/trajectory.tum')
    g = np.loadtxt(glob.glob(f'{d}/data{s}/groundtruth/*.csv')[0], delimiter=',', comments='#')
    w = np.arange(p[0, 0] + 20.0, p[-1, 0], 5.0)
    pe = np.stack([np.interp(w, p[:, 0], p[:, 1 + i]) for i in range(3)], 1)
    pg = np.stack([np.interp(w, g[:, 0] * 1e-9, g[:, 1 + i]) for i in range(3)], 1)
    de, dg = (np.linalg.norm(np.diff(x, axis=0), axis=1) for x in (pe, pg))
    keep = dg > 0.75
    scales.append(de[keep].sum() / dg[keep].sum())
m = np.mean(errs, 0)
print(f'{d.rsplit("/", 1)[-1] + " " + tag:40s} X_v {m[0]:+.3f}  Y_l {m[1]:+.3f}  Y_r {m[2]:+.3f}  alphas {m[3]:+.3f} {m[4]:+.3f}  '
      f'path scale ' + ' '.join(f'{x:.3f}' for x in scales))
PY
}

bed imu25 25 5e-3
bed imu1 1 5e-3
bed imu25_exact_wheels 25 1e-4
variant imu1 default
variant imu25 default
variant imu25 no_common_mode --set filter.odometry.common_mode_bias_compensation=false
variant imu25 yaw_target --set filter.odometry.yaw_target_bias_compensation=true
variant imu25 no_camera --set filter.use_camera=false
variant imu25 told_accel_noise_2x --set imu.accelerometer_noise_density=0.08826
variant imu25 told_wheel_noise_2x --set wheels.speed_noise_density=0.01
variant imu25_exact_wheels default
variant imu25_exact_wheels no_camera --set filter.use_camera=false
# Without wheels xi is not estimated: the vio_only lines show its prior; their path scale is what counts.
variant imu1 vio_only --set filter.use_wheels=false
variant imu25 vio_only --set filter.use_wheels=false
