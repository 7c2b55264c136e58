# Process handling for the scripts that run ROS (sourced: test/ros/ros_node_playback.sh,
# scripts/ros_node_latency.sh). Every process is started in its own process
# group and stopped, with its children, when the script exits for any reason;
# logs go to $tmp, which is removed (kept with SKIDVIO_KEEP_TMP=1).
tmp=$(mktemp -d)
groups=()
cleanup() {
  local status=$?
  local pg
  for pg in "${groups[@]}"; do kill -INT -- "-$pg" 2>/dev/null || true; done
  for pg in "${groups[@]}"; do
    for _ in $(seq 50); do kill -0 -- "-$pg" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$pg" 2>/dev/null || true
  done
  if [ $status -ne 0 ] && [ -d "$tmp" ]; then
    for log in "$tmp"/*.log; do [ -f "$log" ] && { echo "--- $log"; tail -n 30 "$log"; }; done
  fi
  if [ -n "${SKIDVIO_KEEP_TMP:-}" ]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
  exit $status
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Starts "$@" in a new process group (setsid execs: the pid is the group id).
start() {
  local log=$1
  shift
  setsid "$@" > "$tmp/$log" 2>&1 &
  groups+=($!)
  last_pid=$!
}

wait_for() {  # wait_for SECONDS COMMAND...: until COMMAND succeeds
  local deadline=$((SECONDS + $1))
  shift
  until "$@" >/dev/null 2>&1; do
    [ $SECONDS -lt $deadline ] || { echo "FAILED: timed out waiting for: $*"; return 1; }
    sleep 0.2
  done
}


# A roscore on a free port of its own, with its logs in $tmp; waits until it answers.
start_roscore() {
  local port
  port=$("$python" -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
  export ROS_MASTER_URI=http://localhost:$port ROS_HOSTNAME=localhost ROS_HOME=$tmp/ros ROS_LOG_DIR=$tmp/ros/log
  start roscore.log roscore -p "$port"
  wait_for 30 rostopic list
}
