#include "tools/bag/bag_topics.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"
#include "tools/bag/bag_structure_check.h"

namespace skidvio::bag {

namespace {

std::string listTopics(const std::vector<TopicInfo>& topics) {
  std::string s;
  for (const TopicInfo& t : topics) s += (s.empty() ? "" : ", ") + t.topic + " (" + t.type + ")";
  return s.empty() ? "none" : s;
}

struct StreamRule {
  const char* stream;                 ///< "imu0"
  const char* flag;                   ///< "--imu"
  std::vector<const char*> types;     ///< in order of preference
  const char* hint;                   ///< tie-breaker word in the topic name
  bool required;
};

/// The chosen topic and its type; {"", ""} when the stream is not imported.
std::pair<std::string, std::string> pick(const std::vector<TopicInfo>& topics, const std::string& choice,
                                         const StreamRule& rule, const std::string& bag_path) {
  std::string accepted;
  for (const char* t : rule.types) accepted += (accepted.empty() ? "" : " or ") + std::string(t);
  if (choice == kNoTopic) {
    if (rule.required) throw InputError(bag_path, std::string(rule.stream) + " is required; it cannot be 'none'");
    return {};
  }
  if (!choice.empty()) {
    const auto it = std::find_if(topics.begin(), topics.end(), [&](const TopicInfo& t) { return t.topic == choice; });
    if (it == topics.end())
      throw InputError(bag_path, "topic '" + choice + "' (" + rule.stream + ") is not in the bag; its topics: " +
                                     listTopics(topics));
    if (std::find(rule.types.begin(), rule.types.end(), it->type) == rule.types.end())
      throw InputError(bag_path, "topic '" + choice + "' has type " + it->type + "; " + rule.stream + " needs " +
                                     accepted);
    return {it->topic, it->type};
  }
  for (const char* type : rule.types) {
    std::vector<const TopicInfo*> candidates;
    for (const TopicInfo& t : topics) {
      if (t.type == type && t.messages > 0) candidates.push_back(&t);
    }
    if (candidates.empty()) continue;
    if (candidates.size() == 1) return {candidates[0]->topic, type};
    std::vector<const TopicInfo*> hinted;
    for (const TopicInfo* t : candidates) {
      if (t->topic.find(rule.hint) != std::string::npos) hinted.push_back(t);
    }
    if (hinted.size() == 1) return {hinted[0]->topic, type};
    std::string names;
    for (const TopicInfo* t : candidates) names += (names.empty() ? "" : ", ") + t->topic;
    throw InputError(bag_path, std::string("several ") + type + " topics (" + names + "): choose the one for " +
                                   rule.stream + " with " + rule.flag + " or topics." +
                                   std::string(rule.flag).substr(2) + " in the bag-import YAML");
  }
  if (rule.required)
    throw InputError(bag_path, std::string("no ") + accepted + " topic for " + rule.stream +
                                   " in the bag; its topics: " + listTopics(topics));
  return {};
}

}  // namespace

std::vector<std::string> TopicSelection::selected() const {
  std::vector<std::string> s;
  for (const std::string* t : {&imu, &wheels, &camera, &gps}) {
    if (!t->empty()) s.push_back(*t);
  }
  return s;
}

void checkIsRosBag(const std::string& bag_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(bag_path, ec)) throw InputError(bag_path, "no such file");
  if (fs::is_directory(bag_path, ec)) {
    if (fs::exists(fs::path(bag_path) / "metadata.yaml", ec))
      throw InputError(bag_path, "this is a ROS2 bag folder; import-bag reads ROS1 bags (convert it, e.g. with the "
                                 "'rosbags' Python package: rosbags-convert)");
    throw InputError(bag_path, "is a folder, not a ROS1 bag file");
  }
  std::ifstream in(bag_path, std::ios::binary);
  if (!in) throw InputError(bag_path, "cannot open the file");
  char magic[16] = {};
  in.read(magic, sizeof(magic));
  const std::string head(magic, static_cast<std::size_t>(in.gcount()));
  if (head.rfind("#ROSBAG V2.0\n", 0) == 0) return;
  if (head.rfind("#ROSBAG V", 0) == 0)
    throw InputError(bag_path, "ROS1 bag of an old version (" + head.substr(1, 11) +
                                   "); only V2.0 is read: migrate it with 'rosbag reindex'/'rosbag fix'");
  if (head.rfind("SQLite format 3", 0) == 0)
    throw InputError(bag_path, "this is a ROS2 (sqlite3) bag; import-bag reads ROS1 bags");
  throw InputError(bag_path, "not a ROS1 bag (it does not start with '#ROSBAG V2.0')");
}

std::vector<TopicInfo> listBagTopics(const std::string& bag_path) {
  checkIsRosBag(bag_path);
  checkBagStructure(bag_path);  // rosbag trusts every length and offset it reads
  std::map<std::string, TopicInfo> by_topic;
  try {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      TopicInfo& info = by_topic[c->topic];
      info.topic = c->topic;
      info.type = c->datatype;
    }
    for (auto& [name, info] : by_topic) {
      rosbag::View view(bag, rosbag::TopicQuery(name));
      info.messages = view.size();
      if (info.messages > 0) {
        info.first_ns = static_cast<TimeNs>(view.getBeginTime().toNSec());
        info.last_ns = static_cast<TimeNs>(view.getEndTime().toNSec());
      }
    }
  } catch (const rosbag::BagException& e) {
    throw InputError(bag_path, std::string("cannot read the ROS1 bag: ") + e.what());
  }
  std::vector<TopicInfo> topics;
  for (auto& entry : by_topic) topics.push_back(entry.second);
  return topics;
}

TopicSelection selectTopics(const std::vector<TopicInfo>& topics, const BagTopicChoice& choice,
                            const std::string& bag_path) {
  TopicSelection s;
  s.imu = pick(topics, choice.imu, {"imu0", "--imu", {msg_type::kImu}, "data_raw", true}, bag_path).first;
  std::tie(s.wheels, s.wheels_type) =
      pick(topics, choice.wheels, {"wheel0", "--wheels", {msg_type::kJointState, msg_type::kOdometry}, "controller", true},
           bag_path);
  std::tie(s.camera, s.camera_type) =
      pick(topics, choice.camera, {"cam0", "--camera", {msg_type::kImage, msg_type::kCompressedImage}, "image_raw", false},
           bag_path);
  s.gps = pick(topics, choice.gps, {"gps0", "--gps", {msg_type::kNavSatFix}, "fix", false}, bag_path).first;
  return s;
}

}  // namespace skidvio::bag
