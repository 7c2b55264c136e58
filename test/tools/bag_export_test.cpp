// Dataset -> ROS1 bag (tools/bag/bag_exporter.h), checked by importing the
// bag back (tools/bag/bag_importer.h): the dataset comes back. Compiled only
// with the ROS1 bag packages (SKIDVIO_HAVE_ROSBAG).
#ifdef SKIDVIO_HAVE_ROSBAG

#include <catch2/catch.hpp>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "frontend/image_loader.h"
#include "support/temp_dir.h"
#include "tools/bag/bag_exporter.h"
#include "tools/bag/bag_importer.h"

using namespace skidvio;
using namespace skidvio::bag;
using skidvio::test::TempDir;

namespace {

// 1 s of IMU (100 Hz), wheels (50 Hz) and 5 images: grey, and one in colour.
void writeDataset(const std::filesystem::path& dir, TimeNs t0) {
  DatasetWriter out(dir);
  for (int i = 0; i < 100; ++i) {
    ImuSample s;
    s.t_ns = t0 + i * 10'000'000;
    s.w_m = Vec3(0.01 * i, -0.2, 1.0 / 3.0);
    s.a_m = Vec3(0.1, 9.81, -0.3 * std::sin(i));
    out.imu().write(s);
  }
  for (int i = 0; i < 50; ++i) out.wheels().write({t0 + i * 20'000'000 + 5'000'000, 0.7 + 0.01 * i, 0.9 - 0.013 * i});
  out.images();  // creates cam0/data/
  for (int i = 0; i < 5; ++i) {
    const ImageEntry entry{t0 + i * 200'000'000 + 1'000'000, std::to_string(i) + ".png"};
    cv::Mat image(24, 32, i == 2 ? CV_8UC3 : CV_8UC1);
    cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
    REQUIRE(cv::imwrite(out.layout().imagePath(entry).string(), image));
    out.images().write(entry);
  }
  out.close();
}

BagImportOptions importOptions(const BagExportOptions& e) {
  BagImportOptions o;
  o.topics = {e.imu_topic, e.wheels_topic, e.camera_topic.empty() ? kNoTopic : e.camera_topic, kNoTopic};
  o.imu_frame_id = e.imu_frame;
  o.wheel_radius = e.wheel_radius;
  o.effective_track_width = e.effective_track_width;
  return o;
}

void checkSameDataset(const std::filesystem::path& a_dir, const std::filesystem::path& b_dir, TimeNs shift_ns) {
  const Dataset a(a_dir), b(b_dir);
  const std::vector<ImuSample> imu_a = a.openImu().readAll(), imu_b = b.openImu().readAll();
  REQUIRE(imu_a.size() == imu_b.size());
  for (std::size_t i = 0; i < imu_a.size(); ++i) {
    CHECK(imu_b[i].t_ns == imu_a[i].t_ns + shift_ns);
    CHECK(imu_b[i].w_m == imu_a[i].w_m);
    CHECK(imu_b[i].a_m == imu_a[i].a_m);
  }
  const std::vector<WheelSample> w_a = a.openWheels().readAll(), w_b = b.openWheels().readAll();
  REQUIRE(w_a.size() == w_b.size());
  for (std::size_t i = 0; i < w_a.size(); ++i) {
    CHECK(w_b[i].t_ns == w_a[i].t_ns + shift_ns);
    CHECK(w_b[i].v_left == Approx(w_a[i].v_left).epsilon(1e-14));
    CHECK(w_b[i].v_right == Approx(w_a[i].v_right).epsilon(1e-14));
  }
  const std::vector<ImageEntry> i_a = a.openImages().readAll(), i_b = b.openImages().readAll();
  REQUIRE(i_a.size() == i_b.size());
  for (std::size_t i = 0; i < i_a.size(); ++i) {
    CHECK(i_b[i].t_ns == i_a[i].t_ns + shift_ns);
    const cv::Mat pa = loadGreyImage(a.layout().imagePath(i_a[i]).string());
    const cv::Mat pb = loadGreyImage(b.layout().imagePath(i_b[i]).string());
    CHECK(cv::norm(pa, pb, cv::NORM_INF) == 0.0);
  }
}

}  // namespace

TEST_CASE("bag export: import of the exported bag gives the dataset back", "[bag]") {
  const TempDir dir;
  const TimeNs t0 = 1'700'000'000'000'000'000;
  writeDataset(dir.path() / "data", t0);
  BagExportOptions e;
  e.wheel_radius = 0.1651;
  e.effective_track_width = 1.07;
  e.imu_delay_ns = 25'000'000;
  e.camera_delay_ns = 40'000'000;
  for (const bool odometry : {false, true}) {
    for (const bool compressed : {false, true}) {
      DYNAMIC_SECTION("odometry " << odometry << ", compressed " << compressed) {
        e.wheels_as_odometry = odometry;
        e.compressed_images = compressed;
        if (odometry) e.wheels_topic = "/odom";
        const std::string bag = (dir.path() / "out.bag").string();
        const BagExportReport r = exportBag(dir.path() / "data", e, bag);
        CHECK(r.imu == 100);
        CHECK(r.wheels == 50);
        CHECK(r.images == 5);
        importBag(bag, importOptions(e), dir.path() / "back");
        checkSameDataset(dir.path() / "data", dir.path() / "back", 0);
      }
    }
  }
}

TEST_CASE("bag export: record times carry the delays, and zero stamps are refused", "[bag]") {
  const TempDir dir;
  writeDataset(dir.path() / "data", 0);
  BagExportOptions e;
  e.wheel_radius = 0.1;
  e.camera_delay_ns = 40'000'000;
  CHECK_THROWS_WITH(exportBag(dir.path() / "data", e, (dir.path() / "a.bag").string()),
                    Catch::Contains("--time-shift-s"));
  e.time_shift_ns = 1'000'000'000;
  const std::string bag_path = (dir.path() / "b.bag").string();
  exportBag(dir.path() / "data", e, bag_path);
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery({e.camera_topic}));
  long n = 0;
  for (const rosbag::MessageInstance& m : view) {
    const sensor_msgs::Image::ConstPtr image = m.instantiate<sensor_msgs::Image>();
    REQUIRE(image);
    CHECK(static_cast<TimeNs>(m.getTime().toNSec()) - static_cast<TimeNs>(image->header.stamp.toNSec()) ==
          40'000'000);
    CHECK(image->encoding == (n == 2 ? "bgr8" : "mono8"));
    ++n;
  }
  CHECK(n == 5);
  importBag(bag_path, importOptions(e), dir.path() / "back");
  checkSameDataset(dir.path() / "data", dir.path() / "back", e.time_shift_ns);

  e.wheel_radius = 0.0;
  CHECK_THROWS_AS(exportBag(dir.path() / "data", e, bag_path), std::invalid_argument);
}

#endif
