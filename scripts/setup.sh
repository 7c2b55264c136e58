#!/usr/bin/env bash
# Installs what skidvio needs from Debian packages (only what is missing),
# then configures and builds into build/. Quick when everything is present.
#
#   scripts/setup.sh            # install + Release build
#   BUILD_TYPE=Debug scripts/setup.sh
#   SKIDVIO_JOBS=1 scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ make pkg-config libeigen3-dev libopencv-dev libyaml-cpp-dev catch2 libcli11-dev
          libbenchmark-dev
          # evaluation reports as JSON (tools/eval); plots (scripts/plot_run.py)
          nlohmann-json3-dev python3-matplotlib
          # the sliding-window BA (tools/ba, docs/ba.md); optional: skidvio builds without it
          libceres-dev
          # ROS1 bag import (docs/bag_import.md); optional: skidvio builds without them
          librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libgeographiclib-dev
          # the live ROS1 node and its tests (docs/ros.md); optional as well
          libroscpp-dev libtf2-ros-dev libtopic-tools-dev libgeometry-msgs-dev libdiagnostic-msgs-dev
          ros-core python3-rosbag)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing missing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then
    sudo=()
  elif command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
  else
    echo "setup: error: need root or sudo to install: ${missing[*]}" >&2
    exit 1
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=${SKIDVIO_JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" >/dev/null
cmake --build build -j "$jobs"
echo "setup: built build/bin/skidvio"
