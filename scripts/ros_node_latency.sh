#!/usr/bin/env bash
# Latency and CPU of skidvio_ros on one core against `skidvio run` on the same
# data (docs/ros.md "Latency and CPU"): a roscore on a free port, the node
# pinned to one core (taskset), the bag played on another at RATE x.
#   scripts/ros_node_latency.sh BAG CONFIG IMPORT_CONFIG TOPIC,TOPIC[,TOPIC] [RATE] [SECONDS] [WINDOW_S] [ODOMETRY]
# RATE 1 (real time) by default; SECONDS plays only the first seconds of the
# bag; WINDOW_S the node's ~window_s (0.1); ODOMETRY its ~odometry (ahead).
# Binaries from $SKIDVIO_BIN (default build/bin). Prints the node's summary
# (IMU message -> odometry, image -> keyframe, CPU per second of data) and
# run's CPU per second of data on the imported bag.
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n '2,11p' "$0"
  exit 2
fi
bag=$(realpath "$1")
config=$(realpath "$2")
import_config=$(realpath "$3")
IFS=, read -r -a topics <<< "$4"
rate=${5:-1}
seconds=${6:-}
window=${7:-0.1}
odometry=${8:-ahead}
bin=$(realpath "${SKIDVIO_BIN:-build/bin}")
python=/usr/bin/python3
cores=$(nproc)
node_core=0
play_core=$((cores > 1 ? 1 : 0))

source "$(dirname "$0")/../test/ros/ros_processes.sh"

start_roscore
start node.log taskset -c $node_core "$bin/skidvio_ros" _config:="$config" _import_config:="$import_config" \
  _output_dir:="$tmp/node" _window_s:="$window" _odometry:="$odometry"
node_pid=$last_pid
play=(taskset -c $play_core rosbag play --wait-for-subscribers -d 1 -q -r "$rate" "$bag" --topics "${topics[@]}")
[ -z "$seconds" ] || play+=(-u "$seconds")
start play.log "${play[@]}"
wait "$last_pid"
sleep 1
kill -INT "$node_pid"
wait "$node_pid" || true
grep -v WARN "$tmp/node.log" | tail -n 7
echo "machine load while it ran: $(cut -d' ' -f1-3 /proc/loadavg)"

# run on the same messages: the bag imported (cut to the same seconds)
"$bin/skidvio" import-bag "$bag" --out "$tmp/data" --config "$config" --import-config "$import_config" > /dev/null
"$bin/skidvio" run --dataset "$tmp/data" --config "$config" --out "$tmp/run" --quiet > /dev/null
echo "skidvio run on the whole imported bag: $(grep 'CPU (the run' "$tmp/run/report.md" | sed 's/|//g; s/  */ /g')"
