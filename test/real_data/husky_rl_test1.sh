#!/usr/bin/env bash
# End to end on a real Husky bag (docs/real_data.md): import it, run
# wheel-inertial with xi and with the ordinary model, score both against the
# bag's GPS beside the 2-D dead-reckoning baselines, and fail on regression.
#   test/real_data/husky_rl_test1.sh SKIDVIO_EXECUTABLE SOURCE_DIR
# The bag is read from ../shared/data/ beside the clone (or $SKIDVIO_HUSKY_BAG);
# without it the test is skipped (exit 77).
set -euo pipefail
skidvio=$1
src=$2
bag=${SKIDVIO_HUSKY_BAG:-$src/../shared/data/husky_rl_test1.bag}
if [ ! -f "$bag" ]; then
  echo "skipped: $bag not found. It is robot_localization's test/test1.bag" \
       "(cra-ros-pkg/robot_localization on GitHub); put it there or set SKIDVIO_HUSKY_BAG."
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
config=$src/config/husky_rl_test1.yaml
"$skidvio" import-bag "$bag" --out "$tmp/data" --config "$config" \
  --import-config "$src/config/bag_import/husky_rl_test1.yaml" > "$tmp/import.log"
"$skidvio" run --dataset "$tmp/data" --config "$config" --out "$tmp/xi" --quiet
"$skidvio" run --dataset "$tmp/data" --config "$config" --mode ordinary --out "$tmp/ordinary" --quiet
python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
xi = json.load(open(tmp + "/xi/gps_comparison.json"))
ordinary = json.load(open(tmp + "/ordinary/gps_comparison.json"))
def row(name, s):
    print("%-22s RMSE horizontal %6.2f m, path %6.1f m, %d GPS samples"
          % (name, s["rmse_horizontal_m"], s["path_m"], s["gps_samples"]))
row("xi", xi["estimate"])
row("ordinary", ordinary["estimate"])
row("wheels + gyro (2-D)", xi["wheel_gyro"])
row("wheels alone (2-D)", xi["wheels_only"])
failures = []
# The regression guard of issue 18 (measured 2.86 m when it was set).
if not xi["estimate"]["rmse_horizontal_m"] <= 3.0:
    failures.append("xi: horizontal RMSE %.2f m > 3.0 m" % xi["estimate"]["rmse_horizontal_m"])
# No run away: a path more than 2x the wheels' (359 m here) is a divergence.
wheel_path = xi["wheels_only"]["path_m"]
for name, r in (("xi", xi), ("ordinary", ordinary)):
    if not r["estimate"]["path_m"] <= 2.0 * wheel_path:
        failures.append("%s: path %.0f m against the wheels' %.0f m" % (name, r["estimate"]["path_m"], wheel_path))
    if r["estimate"]["gps_samples"] < 900:
        failures.append("%s: only %d GPS samples inside the run" % (name, r["estimate"]["gps_samples"]))
for f in failures:
    print("FAILED: " + f)
sys.exit(1 if failures else 0)
PY
