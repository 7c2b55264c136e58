#include "tools/ros/skidvio_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Path.h>

#include <nlohmann/json.hpp>

#include <ctime>
#include <iomanip>
#include <sstream>

#include "core/error.h"
#include "core/text_file.h"
#include "frontend/image_loader.h"
#include "tools/bag/bag_topics.h"
#include "tools/run/dataset_runner.h"
#include "tools/run/imu_rate_trajectory.h"
#include "tools/run/run_report.h"
#include "tools/run/thread_cpu_clock.h"

namespace skidvio::ros_node {
namespace {

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Images only when the config uses the camera and a topic is given.
CameraFeed cameraFeed(const NodeOptions& o) {
  return o.run.filter.use_camera && o.camera_topic != bag::kNoTopic ? CameraFeed::kImages : CameraFeed::kNone;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

nlohmann::json latencyJson(const LatencyHistogram& h) {
  return {{"count", h.count()}, {"median_ms", h.quantileMs(0.5)}, {"p99_ms", h.quantileMs(0.99)}, {"max_ms", h.maxMs()}};
}

nlohmann::json topicJson(const std::string& topic, const TopicCounters& c, const QueueStreamCounters& q) {
  return {{"topic", topic},           {"messages", c.messages},         {"skipped", c.skipped},
          {"conversion_errors", c.conversion_errors}, {"wrong_type", c.wrong_type}, {"zero_stamps", c.zero_stamps},
          {"seq_gaps", c.seq_gaps},
          {"duplicates", q.duplicates}, {"dropped_late", q.dropped_late}, {"late", q.late},
          {"released_early", q.released_early}};
}

}  // namespace

SkidvioNode::SkidvioNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, NodeOptions options)
    : options_(std::move(options)),
      frames_{options_.odom_frame, options_.base_frame},
      runner_(options_.run, cameraFeed(options_), options_.live,
              {[this](const KeyframeEstimate& e) { onKeyframe(e); },
               options_.odometry == OdometrySource::kInOrder
                   ? std::function<void(const StampedPose&)>([this](const StampedPose& T) { onImuPose(T); })
                   : nullptr,
               {}}),
      imu_convert_(options_.import),
      wheel_convert_(options_.import) {
  // In order, the odometry waits for the window: 1 ms bins.
  if (options_.odometry == OdometrySource::kInOrder) imu_latency_ms_ = LatencyHistogram(1.0);
  const double imu_rate_hz = options_.run.filter.sampling.imu_rate_hz;
  gyro_noise_variance_ = std::pow(options_.run.filter.propagation.noise.sigma_gyro, 2) * imu_rate_hz;
  if (!options_.output_dir.empty()) {
    outputs_.emplace(options_.output_dir, options_.odometry == OdometrySource::kInOrder,
                     imuRateHoldS(options_.run.filter.camera_time_offset));
    RunConfig effective = options_.run;
    writeTextFile(std::filesystem::path(options_.output_dir) / "config_used.yaml", runConfigToYaml(effective));
  }
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  imu_sub_ = nh.subscribe<topic_tools::ShapeShifter>(options_.imu_topic, static_cast<std::uint32_t>(options_.imu_queue_size),
                                                     &SkidvioNode::onImu, this, hints);
  wheel_sub_ = nh.subscribe<topic_tools::ShapeShifter>(options_.wheels_topic,
                                                       static_cast<std::uint32_t>(options_.imu_queue_size),
                                                       &SkidvioNode::onWheels, this, hints);
  if (cameraFeed(options_) == CameraFeed::kImages)
    camera_sub_ = nh.subscribe<topic_tools::ShapeShifter>(options_.camera_topic,
                                                          static_cast<std::uint32_t>(options_.camera_queue_size),
                                                          &SkidvioNode::onCamera, this, hints);
  // Queues of a second of IMU-rate messages: a slow subscriber (rosbag
  // record writing) must not lose any while it catches up.
  odometry_pub_ = private_nh.advertise<nav_msgs::Odometry>("odometry", 1000);
  keyframe_pub_ = private_nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("keyframe", 100);
  path_pub_ = private_nh.advertise<nav_msgs::Path>("path", 1, true);
  status_pub_ = private_nh.advertise<diagnostic_msgs::DiagnosticArray>("status", 10, true);
  idle_timer_ = nh.createWallTimer(ros::WallDuration(std::min(0.05, options_.idle_flush_s / 2)),
                                   &SkidvioNode::onIdleTimer, this);
  status_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / options_.status_rate_hz), &SkidvioNode::onStatusTimer,
                                     this);
  last_message_ = Clock::now();
  status_wall_ = last_message_;
  cpu0_s_ = processCpuSeconds();
  status_cpu_s_ = cpu0_s_;
  ROS_INFO_STREAM("skidvio: " << options_.imu_topic << " (IMU), " << options_.wheels_topic << " (wheels), "
                              << (camera_sub_ ? options_.camera_topic : std::string("no camera"))
                              << "; window " << runner_.windowS() << " s; publishing "
                              << private_nh.getNamespace() << "/{odometry,keyframe,path,status}"
                              << (options_.publish_tf ? ", TF " + frames_.odom + " -> " + frames_.base : ""));
}

// --- input --------------------------------------------------------------------

bool SkidvioNode::checkType(const MessagePtr& msg, SensorStream stream, const std::string& topic, TopicCounters& c,
                            std::initializer_list<const char*> types) {
  ++c.messages;
  last_message_ = Clock::now();
  for (const char* t : types)
    if (msg->getDataType() == t) return true;
  if (c.wrong_type++ == 0) {
    std::string valid;
    for (const char* t : types) valid += (valid.empty() ? "" : " or ") + std::string(t);
    ROS_ERROR_STREAM("skidvio: " << topic << " has type " << msg->getDataType() << "; " << sensorStreamName(stream)
                                 << " needs " << valid << ": its messages are ignored");
  }
  return false;
}

TimeNs SkidvioNode::stamp(const ros::Time& header_stamp, TopicCounters& c) const {
  bool zero = false;
  const TimeNs t = bag::messageStamp(header_stamp, static_cast<TimeNs>(ros::Time::now().toNSec()),
                                     options_.import.stamp, &zero);
  if (zero) ++c.zero_stamps;
  return t;
}

void SkidvioNode::onImu(const MessagePtr& msg) {
  const Clock::time_point arrival = Clock::now();
  if (!checkType(msg, SensorStream::kImu, options_.imu_topic, imu_count_, {bag::msg_type::kImu})) return;
  const sensor_msgs::Imu::ConstPtr imu = msg->instantiate<sensor_msgs::Imu>();
  imu_count_.noteSeq(imu->header.seq);
  std::optional<ImuSample> s;
  try {
    s = imu_convert_.convert(*imu, stamp(imu->header.stamp, imu_count_));
  } catch (const std::invalid_argument& e) {
    if (imu_count_.conversion_errors++ == 0) ROS_ERROR_STREAM("skidvio: " << options_.imu_topic << ": " << e.what());
    return;
  }
  if (!s) {
    ++imu_count_.skipped;
    return;
  }
  const bool newest = !newest_imu_ns_ || s->t_ns > *newest_imu_ns_;
  if (newest) newest_imu_ns_ = s->t_ns;
  const Vec3 w_m = s->w_m;
  if (options_.odometry == OdometrySource::kInOrder) {
    imu_arrivals_[s->t_ns] = arrival;
    if (imu_arrivals_.size() > options_.live.max_queued_samples) imu_arrivals_.erase(imu_arrivals_.begin());
  }
  add(*s);
  if (newest && options_.odometry == OdometrySource::kAhead) {
    if (const std::optional<ImuRatePrediction> p = runner_.predictNewest()) publishOdometry(*p, w_m, arrival);
  }
}

void SkidvioNode::onWheels(const MessagePtr& msg) {
  if (!checkType(msg, SensorStream::kWheels, options_.wheels_topic, wheel_count_,
                 {bag::msg_type::kJointState, bag::msg_type::kOdometry}))
    return;
  if (!wheel_type_checked_) {
    wheel_type_checked_ = true;
    const std::string missing = bag::missingWheelOptions(msg->getDataType(), options_.wheels_topic, options_.import);
    if (!missing.empty()) fatal_ = missing + " (docs/ros.md)";
  }
  if (!fatal_.empty()) return;
  std::optional<WheelSample> s;
  try {
    if (msg->getDataType() == bag::msg_type::kJointState) {
      const sensor_msgs::JointState::ConstPtr m = msg->instantiate<sensor_msgs::JointState>();
      wheel_count_.noteSeq(m->header.seq);
      s = wheel_convert_.convert(*m, stamp(m->header.stamp, wheel_count_));
    } else {
      const nav_msgs::Odometry::ConstPtr m = msg->instantiate<nav_msgs::Odometry>();
      wheel_count_.noteSeq(m->header.seq);
      s = wheel_convert_.convert(*m, stamp(m->header.stamp, wheel_count_));
    }
  } catch (const std::invalid_argument& e) {
    if (wheel_count_.conversion_errors++ == 0)
      ROS_ERROR_STREAM("skidvio: " << options_.wheels_topic << ": " << e.what());
    return;
  }
  if (s) add(*s);
  else ++wheel_count_.skipped;
}

void SkidvioNode::onCamera(const MessagePtr& msg) {
  const Clock::time_point arrival = Clock::now();
  if (!checkType(msg, SensorStream::kCamera, options_.camera_topic, camera_count_,
                 {bag::msg_type::kImage, bag::msg_type::kCompressedImage}))
    return;
  CameraSample c;
  // The message is kept (shared) and converted only if the estimator wants the frame.
  if (msg->getDataType() == bag::msg_type::kImage) {
    const sensor_msgs::Image::ConstPtr m = msg->instantiate<sensor_msgs::Image>();
    camera_count_.noteSeq(m->header.seq);
    c.t_ns = stamp(m->header.stamp, camera_count_);
    c.load_grey = [m] { return greyImage(bag::imageFromMessage(*m)); };
  } else {
    const sensor_msgs::CompressedImage::ConstPtr m = msg->instantiate<sensor_msgs::CompressedImage>();
    camera_count_.noteSeq(m->header.seq);
    c.t_ns = stamp(m->header.stamp, camera_count_);
    c.load_grey = [m] { return greyImage(bag::imageFromMessage(*m)); };
  }
  c.source = options_.camera_topic + " at " + std::to_string(c.t_ns) + " ns";
  // Keyed on the IMU's clock, as the keyframe that may come of it.
  frame_arrivals_[c.t_ns + runner_.queue().options().camera_offset_ns] = arrival;
  if (frame_arrivals_.size() > 4 * options_.live.max_queued_frames) frame_arrivals_.erase(frame_arrivals_.begin());
  add(std::move(c));
}

void SkidvioNode::add(SensorSample sample) {
  const TimeNs t = stampOf(sample);
  if (first_stamp_ns_ < 0) first_stamp_ns_ = t;
  last_stamp_ns_ = std::max(last_stamp_ns_, t);
  guarded([&] { runner_.add(std::move(sample)); });
}

template <class F>
void SkidvioNode::guarded(F work) {
  try {
    work();
  } catch (const std::exception& e) {
    // An image that does not convert or has the wrong size: that frame is lost.
    if (pipeline_errors_++ == 0 || pipeline_errors_ % 100 == 0)
      ROS_ERROR_STREAM("skidvio: " << e.what() << " (" << pipeline_errors_ << " so far)");
  }
  reportNewEvents();
}

double SkidvioNode::dataSeconds() const {
  return last_stamp_ns_ > first_stamp_ns_ ? toSeconds(last_stamp_ns_ - first_stamp_ns_) : 0.0;
}

long SkidvioNode::lateSamples() const {
  long late = 0;
  for (SensorStream st : {SensorStream::kImu, SensorStream::kWheels, SensorStream::kCamera})
    late += runner_.queue().counters(st).late + runner_.queue().counters(st).dropped_late;
  return late;
}

// --- output -------------------------------------------------------------------

void SkidvioNode::publishOdometry(const ImuRatePrediction& p, const Vec3& w_m_I, Clock::time_point arrival) {
  if (last_odometry_ns_ && p.t_ns <= *last_odometry_ns_) return;
  last_odometry_ns_ = p.t_ns;
  odometry_pub_.publish(
      odometryMessage(p, w_m_I, runner_.pipeline().calibration().T_I_O, gyro_noise_variance_, frames_));
  if (options_.publish_tf) tf_.sendTransform(transformMessage(p.t_ns, p.T_G_O, frames_));
  ++odometry_published_;
  imu_latency_ms_.add(msSince(arrival));
}

void SkidvioNode::onImuPose(const StampedPose& T_G_O) {
  if (outputs_) outputs_->writeImuPose(T_G_O);
  const std::optional<ImuRatePrediction> p = runner_.predictLatestProcessed();
  const auto arrival = imu_arrivals_.find(T_G_O.t_ns);
  if (p && arrival != imu_arrivals_.end()) publishOdometry(*p, runner_.lastProcessedImu()->w_m, arrival->second);
  imu_arrivals_.erase(imu_arrivals_.begin(), imu_arrivals_.upper_bound(T_G_O.t_ns));
}

void SkidvioNode::onKeyframe(const KeyframeEstimate& e) {
  keyframe_pub_.publish(keyframeMessage(e, frames_));
  path_.push_back(poseMessage(e.t_ns, e.T_G_O, frames_));
  while (static_cast<int>(path_.size()) > options_.path_max_poses) path_.pop_front();
  // The whole path each keyframe: only built while someone listens (it is
  // latched, so a later subscriber gets the one of the next keyframe).
  if (path_pub_.getNumSubscribers() > 0) {
    nav_msgs::Path path;
    path.header.stamp = rosTime(e.t_ns);
    path.header.frame_id = frames_.odom;
    path.poses.assign(path_.begin(), path_.end());
    path_pub_.publish(path);
  }
  ++keyframes_published_;
  if (outputs_) outputs_->write(e);  // also into trajectory_imu.tum with ~odometry in_order
  if (e.from_camera) {
    const auto it = frame_arrivals_.find(e.t_ns);
    if (it != frame_arrivals_.end()) keyframe_latency_ms_.add(msSince(it->second));
  }
  frame_arrivals_.erase(frame_arrivals_.begin(), frame_arrivals_.upper_bound(e.t_ns));
  last_keyframe_ = e;
}

void SkidvioNode::reportNewEvents() {
  const std::vector<HealthEvent>& events = runner_.pipeline().estimator().events();
  for (; events_reported_ < events.size(); ++events_reported_) {
    const HealthEvent& e = events[events_reported_];
    ROS_WARN_STREAM("skidvio: " << fixed(toSeconds(e.t_ns), 3) << " s: " << e.what);
    recent_events_.push_back(e);
    if (recent_events_.size() > 20) recent_events_.pop_front();
  }
}

void SkidvioNode::onIdleTimer(const ros::WallTimerEvent&) {
  // Every sensor silent for a while: process what is queued rather than wait.
  if (runner_.queue().empty() || msSince(last_message_) < 1e3 * options_.idle_flush_s) return;
  guarded([&] { runner_.flush(); });
}

void SkidvioNode::onStatusTimer(const ros::WallTimerEvent&) {
  using diagnostic_msgs::DiagnosticStatus;
  using diagnostic_msgs::KeyValue;
  const Estimator& estimator = runner_.pipeline().estimator();
  const EstimatorCounters& c = estimator.counters();
  DiagnosticStatus s;
  s.name = "skidvio";
  s.hardware_id = frames_.base;
  auto value = [&](const std::string& key, const std::string& v) {
    KeyValue kv;
    kv.key = key;
    kv.value = v;
    s.values.push_back(kv);
  };
  const double cpu = processCpuSeconds();
  const double wall_s = 1e-3 * msSince(status_wall_);
  value("cpu_percent", fixed(wall_s > 0 ? 100.0 * (cpu - status_cpu_s_) / wall_s : 0.0, 1));
  status_cpu_s_ = cpu;
  status_wall_ = Clock::now();
  const double data_s = dataSeconds();
  value("cpu_s_per_s_of_data", fixed(data_s > 0 ? (cpu - cpu0_s_) / data_s : 0.0, 4));
  value("resident_mb", fixed(residentMegabytes(), 1));
  value("initialized", estimator.initialized() ? "true" : "false");
  value("keyframes", std::to_string(c.keyframes));
  if (last_keyframe_) {
    static const char* kXiNames[] = {"X_v", "Y_l", "Y_r", "alpha_l", "alpha_r"};
    for (int i = 0; i < 5; ++i)
      value("xi." + std::string(kXiNames[i]), fixed(last_keyframe_->xi(i), 4) + " +- " + fixed(last_keyframe_->xi_sigma(i), 4));
    value("xi.degenerate", last_keyframe_->xi_degenerate ? "true" : "false");
  }
  value("imu_latency_ms.median", fixed(imu_latency_ms_.quantileMs(0.5), 3));
  value("imu_latency_ms.p99", fixed(imu_latency_ms_.quantileMs(0.99), 3));
  value("keyframe_latency_ms.median", fixed(keyframe_latency_ms_.quantileMs(0.5), 1));
  value("queue_depth", std::to_string(runner_.queue().size()));
  const long late = lateSamples();
  long early = 0;
  for (SensorStream st : {SensorStream::kImu, SensorStream::kWheels, SensorStream::kCamera})
    early += runner_.queue().counters(st).released_early;
  value("late_samples", std::to_string(late));
  value("released_early_samples", std::to_string(early));
  value("messages_lost_in_transport", std::to_string(imu_count_.seq_gaps + wheel_count_.seq_gaps + camera_count_.seq_gaps));
  value("message_errors", std::to_string(imu_count_.conversion_errors + wheel_count_.conversion_errors +
                                         camera_count_.conversion_errors + imu_count_.wrong_type +
                                         wheel_count_.wrong_type + camera_count_.wrong_type + pipeline_errors_));
  value("events_total", std::to_string(events_reported_));
  for (const HealthEvent& e : recent_events_) value("event", fixed(toSeconds(e.t_ns), 3) + " s: " + e.what);
  // OK; WARN with new events or late samples since the last status; ERROR when no estimate comes although data does.
  s.level = DiagnosticStatus::OK;
  s.message = estimator.initialized() ? "tracking" : "waiting for IMU and wheel data";
  if (!recent_events_.empty() || late > status_late_) {
    s.level = DiagnosticStatus::WARN;
    s.message = recent_events_.empty()
                    ? std::to_string(late - status_late_) + " samples arrived later than the window (~window_s)"
                    : recent_events_.back().what;
  }
  status_late_ = late;
  if (!fatal_.empty() || (!estimator.initialized() && data_s > 10.0)) {
    s.level = DiagnosticStatus::ERROR;
    s.message = !fatal_.empty() ? fatal_ : "not initialized after 10 s of data (do the IMU and wheel stamps overlap?)";
  }
  recent_events_.clear();
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  a.status.push_back(s);
  status_pub_.publish(a);
}

// --- end ----------------------------------------------------------------------

void SkidvioNode::finish() {
  guarded([&] { runner_.finish(); });
  onStatusTimer(ros::WallTimerEvent());
  if (outputs_) {
    outputs_->close();
    writeReport();
  }
}

std::string SkidvioNode::summaryText() const {
  const double cpu = processCpuSeconds() - cpu0_s_;
  const double data_s = dataSeconds();
  std::ostringstream out;
  out << "skidvio_ros: " << imu_count_.messages << " IMU, " << wheel_count_.messages << " wheel, "
      << camera_count_.messages << " camera messages over " << fixed(data_s, 1) << " s of data; "
      << keyframes_published_ << " keyframes, " << odometry_published_ << " odometry messages\n"
      << "  CPU " << fixed(cpu, 3) << " s (" << fixed(data_s > 0 ? cpu / data_s : 0.0, 4) << " s per s of data)\n"
      << "  IMU message -> odometry: median " << fixed(imu_latency_ms_.quantileMs(0.5), 3) << " ms, p99 "
      << fixed(imu_latency_ms_.quantileMs(0.99), 3) << " ms, max " << fixed(imu_latency_ms_.maxMs(), 3) << " ms\n"
      << "  image message -> keyframe: median " << fixed(keyframe_latency_ms_.quantileMs(0.5), 2) << " ms, p99 "
      << fixed(keyframe_latency_ms_.quantileMs(0.99), 2) << " ms (" << keyframe_latency_ms_.count() << " keyframes)\n";
  out << "  messages lost in transport (header.seq gaps): " << imu_count_.seq_gaps + wheel_count_.seq_gaps + camera_count_.seq_gaps
      << "; samples later than the window: " << lateSamples() << "; message errors: "
      << imu_count_.conversion_errors + wheel_count_.conversion_errors + camera_count_.conversion_errors +
             pipeline_errors_
      << "\n";
  return out.str();
}

void SkidvioNode::writeReport() const {
  const EstimatorCounters& c = runner_.pipeline().estimator().counters();
  const TimeOrderedQueue& q = runner_.queue();
  const double cpu = processCpuSeconds() - cpu0_s_;
  const double data_s = dataSeconds();
  nlohmann::json j;
  j["topics"] = {{"imu0", topicJson(options_.imu_topic, imu_count_, q.counters(SensorStream::kImu))},
                 {"wheel0", topicJson(options_.wheels_topic, wheel_count_, q.counters(SensorStream::kWheels))},
                 {"cam0", topicJson(options_.camera_topic, camera_count_, q.counters(SensorStream::kCamera))}};
  j["queue"] = {{"window_s", runner_.windowS()}, {"max_depth", q.maxDepth()}};
  j["pipeline_errors"] = pipeline_errors_;
  j["estimator"] = {{"imu_samples", c.imu_samples}, {"wheel_samples", c.wheel_samples}, {"frames", c.frames},
                    {"keyframes", c.keyframes},     {"wheel_keyframes", c.wheel_keyframes},
                    {"events", runner_.pipeline().estimator().events().size()}};
  j["published"] = {{"odometry", odometry_published_}, {"keyframes", keyframes_published_}};
  j["latency"] = {{"imu_to_odometry", latencyJson(imu_latency_ms_)},
                  {"image_to_keyframe", latencyJson(keyframe_latency_ms_)}};
  j["cpu"] = {{"process_s", cpu}, {"data_s", data_s}, {"process_s_per_s_of_data", data_s > 0 ? cpu / data_s : 0.0},
              {"estimator_keyframe_s", runner_.pipeline().estimatorCpuS()},
              {"image_decode_ms_total", runner_.pipeline().decodeMs().totalMs()},
              {"tracking_ms_total", runner_.pipeline().trackingMs().totalMs()}};
  j["peak_resident_mb"] = peakResidentMegabytes();
  const std::filesystem::path dir(options_.output_dir);
  writeTextFile(dir / "node_report.json", j.dump(2) + "\n");
  writeTextFile(dir / "node_report.txt", summaryText());
}

}  // namespace skidvio::ros_node
