#!/usr/bin/env bash
# skidvio_ros live (docs/ros.md "Same estimates as run"): start a real roscore
# on a free port, play a bag into the node with `rosbag play`, record what it
# publishes with `rosbag record`, and check it against `skidvio run` on the
# imported bag (test/ros/check_node_outputs.py): the keyframe files bit for
# bit, the published keyframes, odometry, TF and status.
#   test/ros/ros_node_playback.sh husky|sim SKIDVIO SKIDVIO_ROS SOURCE_DIR
# husky: the real Husky bag from ../shared/data (skipped, exit 77, without it).
# sim:   a simulated `short` cut to 15 s with rendered images, written as a bag
#        by `skidvio export-bag` with transport delays (camera 40 ms late).
# Every process it starts (roscore, the node, rosbag record/play) runs in its
# own process group and is stopped on exit, failure included.
# SKIDVIO_KEEP_TMP=1 keeps the working folder (bags, logs) for a look.
set -euo pipefail
case_name=$1
skidvio=$2
skidvio_ros=$3
src=$4

python=/usr/bin/python3  # Debian's python3-rosbag lives there, not in a pyenv
if ! "$python" -c "import rosbag" 2>/dev/null || ! command -v roscore >/dev/null || ! command -v rosbag >/dev/null; then
  echo "skipped: needs ros-core (roscore), rosbag and python3-rosbag from Debian"
  exit 77
fi

# shellcheck source=test/ros/ros_processes.sh
source "$(dirname "$0")/ros_processes.sh"

# --- the data and the reference run --------------------------------------------
case $case_name in
  husky)
    bag=${SKIDVIO_HUSKY_BAG:-$src/../shared/data/husky_rl_test1.bag}
    if [ ! -f "$bag" ]; then
      echo "skipped: $bag not found (robot_localization's test/test1.bag; see test/real_data/husky_rl_test1.sh)"
      exit 77
    fi
    config=$src/config/husky_rl_test1.yaml
    import_config=$src/config/bag_import/husky_rl_test1.yaml
    topics=(/imu/data /husky_velocity_controller/odom)
    rate=20
    odometry=in_order  # the IMU-rate poses of run --imu-rate, exactly
    window=2.0
    ;;
  sim)
    printf 'max_duration_s: 15\n' > "$tmp/scenario.yaml"
    "$skidvio" simulate --scenario short --seed 3 --scenario-file "$tmp/scenario.yaml" --render \
      --out "$tmp/sim" > "$tmp/simulate.log" 2>&1
    config=$tmp/sim/config.yaml
    import_config=$src/config/bag_import/sim.yaml
    bag=$tmp/sim.bag
    "$skidvio" export-bag "$tmp/sim" --out "$bag" --import-config "$import_config" --time-shift-s 1000 \
      --delays-ms 2,1,40 > "$tmp/export.log"
    topics=(/imu/data /joint_states /camera/image_raw)
    rate=3
    odometry=ahead  # the default: a pose as each IMU message arrives
    window=1.0
    ;;
  *)
    echo "usage: $0 husky|sim SKIDVIO SKIDVIO_ROS SOURCE_DIR"
    exit 2
    ;;
esac
"$skidvio" import-bag "$bag" --out "$tmp/data" --config "$config" --import-config "$import_config" > "$tmp/import.log"
"$skidvio" run --dataset "$tmp/data" --config "$config" --out "$tmp/run" --imu-rate --quiet > "$tmp/run.log"

# --- roscore ---------------------------------------------------------------------
start_roscore

subscribed() { rostopic info "$1" | grep -q record; }
lost_in_transport() {  # messages the node missed by header.seq (the bags have none)
  "$python" -c 'import json, sys; r = json.load(open(sys.argv[1])); print(sum(t["seq_gaps"] for t in r["topics"].values()))' \
    "$tmp/node/node_report.json"
}

# The node, the recorder of what it publishes, the player; all stopped at the end.
play_once() {
  local rate=$1
  rm -rf "$tmp/node" "$tmp/published.bag"
  # A wide window and deep queues: a loaded machine may hold one topic's
  # messages back by 100 ms of wall time, far more data time at $rate x.
  start node.log "$skidvio_ros" _config:="$config" _import_config:="$import_config" _output_dir:="$tmp/node" \
    _window_s:=$window _odometry:=$odometry _status_rate_hz:=5.0 _camera_queue_size:=1000 _imu_queue_size:=20000
  local node_pid=$last_pid
  start record.log rosbag record --tcpnodelay -O "$tmp/published.bag" /skidvio/keyframe /skidvio/odometry \
    /skidvio/path /skidvio/status /tf
  local record_pid=$last_pid
  wait_for 30 subscribed /skidvio/odometry
  wait_for 30 subscribed /skidvio/keyframe
  wait_for 30 subscribed /tf
  sleep 1  # registered is not yet connected
  start play.log rosbag play --wait-for-subscribers --queue=100000 -d 1 -q -r "$rate" "$bag" --topics "${topics[@]}"
  wait "$last_pid"
  sleep 1  # the node's window and idle flush
  kill -INT "$node_pid"
  local node_status=0
  wait "$node_pid" || node_status=$?
  kill -INT "$record_pid"
  wait "$record_pid" || true
  grep -v "WARN" "$tmp/node.log" | tail -n 8
  if [ $node_status -ne 0 ]; then
    echo "FAILED: skidvio_ros exited with $node_status"
    exit 1
  fi
}

# --- play, and once more at half the rate if the transport lost messages ------------
play_once "$rate"
lost=$(lost_in_transport)
if [ "$lost" -gt 0 ]; then
  echo "the transport lost $lost messages at ${rate}x (a loaded machine); again at half the rate"
  play_once "$("$python" -c "print($rate / 2)")"
  lost=$(lost_in_transport)
  [ "$lost" -eq 0 ] || { echo "FAILED: $lost messages lost in transport"; exit 1; }
fi
"$python" "$src/test/ros/check_node_outputs.py" --run "$tmp/run" --node "$tmp/node" \
  --published "$tmp/published.bag" --bag "$bag" --imu-topic "${topics[0]}" --odometry $odometry
