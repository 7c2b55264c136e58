#!/usr/bin/env python3
"""What skidvio_ros published on a played bag, against `skidvio run` on the
imported bag (docs/ros.md "Same estimates as run"). Exit 1 on a difference.

  check_node_outputs.py --run RUN_DIR --node NODE_OUTPUT_DIR
                        --published RECORDED.bag --bag PLAYED.bag --imu-topic TOPIC

- the node's per-keyframe files (~output_dir) equal run's byte for byte;
- every published keyframe pose is run's (to the TUM file's precision);
- nothing arrived later than the window, no message error;
- one odometry message per IMU message after initialization, stamps
  increasing, each the pose run --imu-rate gives at that IMU sample up to the
  keyframe updates still in the window; the TF carries the same poses;
- status messages with xi and its sigma.
Needs Debian's python3-rosbag (the recorded messages are decoded from the
definitions stored in the bag)."""
import argparse
import filecmp
import json
import math
import sys

import rosbag

IDENTICAL_FILES = ["trajectory.tum", "xi.csv", "pose_cov.csv", "imu_state.csv"]


def read_tum(path):
    poses = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = [float(x) for x in line.split()]
            poses[round(v[0] * 1e9)] = v[1:]
    return poses


def pose_distance(a, b):
    """Position distance (m) and rotation angle (rad) between [x y z qx qy qz qw] poses."""
    dp = math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3)))
    dot = abs(sum(a[3 + i] * b[3 + i] for i in range(4)))
    return dp, 2.0 * math.acos(min(1.0, dot))


def nearest(poses_by_ns, t_ns, tolerance_ns=2000):
    """The pose stamped t_ns (TUM seconds lose a little of the ns)."""
    if t_ns in poses_by_ns:
        return poses_by_ns[t_ns]
    for d in range(1, tolerance_ns + 1, 1):
        for t in (t_ns - d, t_ns + d):
            if t in poses_by_ns:
                return poses_by_ns[t]
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", required=True)
    ap.add_argument("--node", required=True)
    ap.add_argument("--published", required=True)
    ap.add_argument("--bag", required=True)
    ap.add_argument("--imu-topic", required=True)
    ap.add_argument("--odometry", choices=["ahead", "in_order"], default="ahead",
                    help="the node's ~odometry: in_order must equal run --imu-rate exactly")
    a = ap.parse_args()
    failures = []

    # 1. The keyframe files of the node are run's (in order, the IMU-rate one too).
    for name in IDENTICAL_FILES + (["trajectory_imu.tum"] if a.odometry == "in_order" else []):
        same = filecmp.cmp(a.run + "/" + name, a.node + "/" + name, shallow=False)
        print("%-16s %s" % (name, "identical to run's" if same else "DIFFERS from run's"))
        if not same:
            failures.append(name + " differs from run's")

    report = json.load(open(a.node + "/node_report.json"))
    late = sum(t["late"] + t["dropped_late"] + t["released_early"] for t in report["topics"].values())
    errors = report["pipeline_errors"] + sum(t["conversion_errors"] + t["wrong_type"] for t in report["topics"].values())
    print("samples later than the window %d, message errors %d" % (late, errors))
    if late:
        failures.append("%d samples later than the window (the comparison needs none)" % late)
    if errors:
        failures.append("%d message errors" % errors)

    # 2. What was published.
    run_keyframes = read_tum(a.run + "/trajectory.tum")
    run_imu_rate = read_tum(a.run + "/trajectory_imu.tum")
    published = rosbag.Bag(a.published)
    keyframes, odometry, tf, status = [], [], [], []
    for topic, m, _ in published.read_messages():
        if topic == "/skidvio/keyframe":
            p = m.pose.pose
            keyframes.append((m.header.stamp.to_nsec(), [p.position.x, p.position.y, p.position.z, p.orientation.x,
                                                         p.orientation.y, p.orientation.z, p.orientation.w],
                              list(m.pose.covariance)))
        elif topic == "/skidvio/odometry":
            p = m.pose.pose
            odometry.append((m.header.stamp.to_nsec(), [p.position.x, p.position.y, p.position.z, p.orientation.x,
                                                        p.orientation.y, p.orientation.z, p.orientation.w]))
        elif topic == "/tf":
            for t in m.transforms:
                if t.header.frame_id == "odom" and t.child_frame_id == "base_link":
                    tf.append(t.header.stamp.to_nsec())
        elif topic == "/skidvio/status":
            status.append({kv.key: kv.value for kv in m.status[0].values})

    # Keyframes: the same stamps and poses as trajectory.tum (6 decimals there).
    print("keyframes: %d published, %d in run's trajectory.tum" % (len(keyframes), len(run_keyframes)))
    if len(keyframes) != len(run_keyframes):
        failures.append("published %d keyframes, run has %d" % (len(keyframes), len(run_keyframes)))
    worst_p = worst_r = 0.0
    for t, pose, cov in keyframes:
        ref = nearest(run_keyframes, t)
        if ref is None:
            failures.append("keyframe at %d ns is not in run's trajectory" % t)
            break
        dp, dr = pose_distance(pose, ref)
        worst_p, worst_r = max(worst_p, dp), max(worst_r, dr)
        if not all(math.isfinite(c) for c in cov) or min(cov[0], cov[7], cov[14], cov[21], cov[28], cov[35]) <= 0:
            failures.append("keyframe at %d ns: covariance not positive" % t)
            break
    print("keyframe poses against run's: largest %.2e m, %.2e rad" % (worst_p, worst_r))
    if worst_p > 2e-6 or worst_r > 2e-6:
        failures.append("published keyframe poses differ from run's (%.2e m, %.2e rad)" % (worst_p, worst_r))

    # Odometry at IMU rate.
    imu_messages = rosbag.Bag(a.bag).get_message_count(topic_filters=[a.imu_topic])
    stamps = [t for t, _ in odometry]
    increasing = all(b > a_ for a_, b in zip(stamps, stamps[1:]))
    print("odometry: %d messages for %d IMU messages (%d poses in run's trajectory_imu.tum), stamps %s"
          % (len(odometry), imu_messages, len(run_imu_rate), "increasing" if increasing else "NOT increasing"))
    if not increasing:
        failures.append("odometry stamps not increasing")
    # One odometry message per IMU-rate pose of run (trajectory_imu.tum also
    # holds the keyframes) from the first one on: ahead, the node's estimator
    # initializes a window after the IMU sample that first gets a pose.
    published = report["published"]["odometry"]
    expected = [t for t in run_imu_rate if stamps and t >= stamps[0] and nearest(run_keyframes, t, 0) is None]
    print("odometry: %d published, %d recorded, run has %d IMU-rate poses from the first one on"
          % (published, len(odometry), len(expected)))
    if published < 0.995 * len(expected) or published > imu_messages:
        failures.append("odometry: %d messages published, run has %d IMU-rate poses" % (published, len(expected)))
    # rosbag record's subscriber queue holds 100 messages: on a loaded
    # machine it may lose some of the 400-800 Hz odometry; what it has is checked.
    if len(odometry) < 0.8 * published:
        failures.append("published %d odometry messages, recorded only %d" % (published, len(odometry)))
    distances = []
    for t, pose in odometry:
        ref = nearest(run_imu_rate, t)
        # At a keyframe's stamp run's file has the updated pose, the odometry the prediction.
        if ref is not None and nearest(run_keyframes, t, 0) is None:
            distances.append(pose_distance(pose, ref)[0])
    distances.sort()
    if len(distances) < 0.95 * len(odometry):
        failures.append("only %d of %d odometry stamps are IMU samples of run" % (len(distances), len(odometry)))
    if distances:
        median, p99 = distances[len(distances) // 2], distances[int(0.99 * (len(distances) - 1))]
        print("odometry against run --imu-rate: median %.2e m, p99 %.3f m, max %.3f m"
              % (median, p99, distances[-1]))
        if a.odometry == "in_order" and distances[-1] > 2e-6:
            failures.append("in-order odometry differs from run's IMU-rate poses (max %.2e m)" % distances[-1])
        # Ahead: run's prediction but for the keyframe updates still in the
        # window when the IMU sample arrived (docs/ros.md "Odometry").
        if a.odometry == "ahead" and (median > 0.05 or distances[-1] > 0.5):
            failures.append("odometry far from run's IMU-rate poses (median %.2e m, max %.3f m)"
                            % (median, distances[-1]))
    print("TF odom -> base_link: %d transforms" % len(tf))
    if len(tf) < 0.8 * published or len(tf) > published:
        failures.append("%d TF transforms recorded for %d odometry messages" % (len(tf), published))

    # Status.
    with_xi = [s for s in status if "xi.X_v" in s]
    print("status: %d messages, %d with xi (last: X_v %s, cpu %s %%)"
          % (len(status), len(with_xi), with_xi[-1]["xi.X_v"] if with_xi else "-",
             with_xi[-1].get("cpu_percent", "-") if with_xi else "-"))
    if not with_xi or "+-" not in with_xi[-1]["xi.X_v"]:
        failures.append("no status message with xi and its sigma")

    lat = report["latency"]
    print("latency: IMU message -> odometry median %.3f ms, p99 %.3f ms; image -> keyframe median %.2f ms"
          % (lat["imu_to_odometry"]["median_ms"], lat["imu_to_odometry"]["p99_ms"],
             lat["image_to_keyframe"]["median_ms"]))
    print("CPU: node %.4f s per s of data" % report["cpu"]["process_s_per_s_of_data"])
    for f in failures:
        print("FAILED: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
