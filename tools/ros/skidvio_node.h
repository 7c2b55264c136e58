#pragma once
/// The `skidvio_ros` node (docs/ros.md): subscribes to the IMU, wheel and
/// camera topics, converts each message as `import-bag` does
/// (tools/bag/message_conversion.h), hands the samples to a LiveRunner (the
/// run's queue and pipeline), and publishes
///   ~odometry  nav_msgs/Odometry at IMU rate (pose with covariance, twist)
///   ~keyframe  geometry_msgs/PoseWithCovarianceStamped per keyframe
///   ~path      nav_msgs/Path of the latest keyframes (bounded)
///   ~status    diagnostic_msgs/DiagnosticArray: health events, xi with sigma, CPU, latency
///   TF         odom -> base at IMU rate
/// A fault in a message (a wrong type, an unconvertible image) is logged and
/// counted, never fatal; only options that cannot work (e.g. JointState
/// wheels without a wheel radius) stop the node, with the reason.
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>
#include <topic_tools/shape_shifter.h>

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "tools/bag/message_conversion.h"
#include "tools/ros/node_options.h"
#include "tools/ros/ros_messages.h"
#include "tools/run/latency_histogram.h"
#include "tools/run/live_runner.h"
#include "tools/run/run_outputs.h"

namespace skidvio::ros_node {

/// Message counts of one input topic.
struct TopicCounters {
  long messages = 0;
  long skipped = 0;            ///< converted to nothing (no data, non-finite, no joints)
  long conversion_errors = 0;  ///< could not be converted (e.g. an IMU frame without R_I_M, an image encoding)
  long wrong_type = 0;         ///< a message type the stream does not take
  long zero_stamps = 0;        ///< header.stamp zero: the arrival time used
  /// Messages missing by header.seq (lost in transport: a full subscriber
  /// queue, a slow network); a seq that goes back (a restarted driver) is not counted.
  long seq_gaps = 0;
  std::optional<std::uint32_t> last_seq;
  void noteSeq(std::uint32_t seq) {
    if (last_seq && seq > *last_seq + 1) seq_gaps += seq - *last_seq - 1;
    last_seq = seq;
  }
};

class SkidvioNode {
 public:
  /// Subscribes and advertises. Throws InputError for an output folder that
  /// cannot be written; std::invalid_argument for an inconsistent config.
  SkidvioNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, NodeOptions options);

  /// End of the data (SIGINT, SIGTERM): processes everything queued and the
  /// estimator's pending keyframe, publishes them, writes the report.
  void finish();
  /// Set when the options turned out unusable on the first message (the
  /// node should stop and say why).
  const std::string& fatalError() const { return fatal_; }
  /// One line per figure of the report (also node_report.json in ~output_dir).
  std::string summaryText() const;

 private:
  using Clock = std::chrono::steady_clock;
  using MessagePtr = topic_tools::ShapeShifter::ConstPtr;

  void onImu(const MessagePtr& msg);
  void onWheels(const MessagePtr& msg);
  void onCamera(const MessagePtr& msg);
  bool checkType(const MessagePtr& msg, SensorStream stream, const std::string& topic, TopicCounters& c,
                 std::initializer_list<const char*> types);
  /// The sample's time (bag::messageStamp with the arrival time as fallback).
  TimeNs stamp(const ros::Time& header_stamp, TopicCounters& c) const;
  /// Adds to the runner; a fault of the pipeline is logged and counted.
  void add(SensorSample sample);
  /// Runs work on the runner: a fault is logged and counted, never fatal;
  /// then the estimator's new health events are reported.
  template <class F>
  void guarded(F work);
  double dataSeconds() const;  ///< first to latest stamp received
  long lateSamples() const;    ///< released out of order or dropped as older than their stream
  /// Publishes the odometry (and TF) of a prediction newer than the last one.
  void publishOdometry(const ImuRatePrediction& p, const Vec3& w_m_I, Clock::time_point arrival);
  /// In order (~odometry in_order): the pipeline's pose at a processed IMU sample.
  void onImuPose(const StampedPose& T_G_O);
  void onKeyframe(const KeyframeEstimate& e);
  void reportNewEvents();
  void onIdleTimer(const ros::WallTimerEvent&);
  void onStatusTimer(const ros::WallTimerEvent&);
  void writeReport() const;

  NodeOptions options_;
  Frames frames_;
  LiveRunner runner_;
  bag::ImuConverter imu_convert_;
  bag::WheelConverter wheel_convert_;
  double gyro_noise_variance_ = 0.0;  ///< sigma_gyro^2 / dt of the configured IMU rate
  std::optional<RunOutputs> outputs_;

  ros::Subscriber imu_sub_, wheel_sub_, camera_sub_;
  ros::Publisher odometry_pub_, keyframe_pub_, path_pub_, status_pub_;
  tf2_ros::TransformBroadcaster tf_;
  ros::WallTimer idle_timer_, status_timer_;

  TopicCounters imu_count_, wheel_count_, camera_count_;
  std::string fatal_;
  bool wheel_type_checked_ = false;
  long pipeline_errors_ = 0;
  std::optional<TimeNs> newest_imu_ns_, last_odometry_ns_;
  TimeNs first_stamp_ns_ = -1, last_stamp_ns_ = -1;
  Clock::time_point last_message_;
  long odometry_published_ = 0, keyframes_published_ = 0;
  std::deque<geometry_msgs::PoseStamped> path_;
  /// Arrival of camera frames not yet processed (IMU clock stamp -> arrival), bounded.
  std::map<TimeNs, Clock::time_point> frame_arrivals_;
  /// Arrival of IMU messages not yet processed, for ~odometry in_order (bounded).
  std::map<TimeNs, Clock::time_point> imu_arrivals_;
  // 0.01 ms bins up to 100 ms; 1 ms up to 10 s where the window is included.
  LatencyHistogram imu_latency_ms_, keyframe_latency_ms_{1.0};
  std::size_t events_reported_ = 0;
  std::deque<HealthEvent> recent_events_;  ///< since the last status message
  std::optional<KeyframeEstimate> last_keyframe_;
  double cpu0_s_ = 0.0, status_cpu_s_ = 0.0;
  long status_late_ = 0;  ///< lateSamples() at the last status message
  Clock::time_point status_wall_;
};

}  // namespace skidvio::ros_node
