// Dataset folders: required and optional files, DatasetWriter -> Dataset.
#include "core/dataset.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "support/temp_dir.h"

using namespace skidvio;
using Catch::Contains;
using skidvio::test::TempDir;

TEST_CASE("A dataset without its required files names the missing path", "[dataset]") {
  TempDir dir;
  CHECK_THROWS_WITH(Dataset(dir.path() / "nope"), Contains("nope") && Contains("dataset folder"));
  CHECK_THROWS_WITH(Dataset(dir.path()), Contains((dir.path() / "imu0/data.csv").string()));
  dir.write("imu0/data.csv", "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n1,0,0,0,0,0,9.8\n");
  CHECK_THROWS_WITH(Dataset(dir.path()), Contains((dir.path() / "wheel0/data.csv").string()));
  CHECK_THROWS_AS(Dataset(dir.path()), InputError);
  dir.write("wheel0/data.csv", "#timestamp [ns],v_left,v_right\n1,0,0\n");
  const Dataset dataset(dir.path());
  CHECK(dataset.has(DatasetFile::kImu));
  CHECK(dataset.has(DatasetFile::kWheels));
  for (DatasetFile f : {DatasetFile::kImages, DatasetFile::kTracks, DatasetFile::kGroundtruth, DatasetFile::kGps,
                        DatasetFile::kXiTruth}) {
    CHECK_FALSE(dataset.has(f));
  }
  CHECK_THROWS_WITH(dataset.openGroundtruth(), Contains("groundtruth/data.csv") && Contains("got none"));
  CHECK(dataset.openImu().readAll().size() == 1);
}

TEST_CASE("The dataset's policy reaches its readers", "[dataset]") {
  TempDir dir;
  dir.write("imu0/data.csv", "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n1,0,0,0,0,0,9.8\n1,0,0,0,0,0,9.8\n");
  dir.write("wheel0/data.csv", "#timestamp [ns],v_left,v_right\n1,0,0\n");
  CHECK(Dataset(dir.path()).openImu().readAll().size() == 1);
  CHECK_THROWS_WITH(Dataset(dir.path(), TimestampPolicy::kError).openImu().readAll(),
                    Contains("imu0/data.csv:3") && Contains("duplicated"));
}

TEST_CASE("DatasetWriter writes a folder that Dataset reads back", "[dataset]") {
  TempDir dir;
  const auto root = dir.path() / "sim";
  {
    DatasetWriter out(root);
    out.imu().write(ImuSample{1000, Vec3(0.1, 0.2, 0.3), Vec3(0, 0, 9.81)});
    out.imu().write(ImuSample{6000, Vec3(0.1, 0.2, 0.3), Vec3(0, 0, 9.81)});
    out.wheels().write(WheelSample{1000, 0.5, 0.6});
    out.tracks().write(FeatureFrame{1000, {{3, Vec2(1, 2)}}});
    out.groundtruth().write(StampedPose{1000, Pose(Exp(Vec3(0, 0, 0.5)), Vec3(1, 2, 3))});
    out.gps().write(GpsSample{1000, Vec3(1, 2, 3)});
    Xi xi;
    xi << 0.01, 0.3, -0.28, 0.9, 0.95;
    out.xiTruth().write(StampedXi{1000, xi, std::nullopt});
    const ImageEntry image{1000, "1000.png"};
    out.images().write(image);
    CHECK(std::filesystem::is_directory(out.layout().imageDir()));
    CHECK(out.layout().imagePath(image) == root / "cam0" / "data" / "1000.png");
    out.close();
  }
  const Dataset dataset(root, TimestampPolicy::kError);
  for (DatasetFile f : kAllDatasetFiles) CHECK(dataset.has(f));
  CHECK(dataset.openImu().readAll().size() == 2);
  CHECK(dataset.openWheels().readAll()[0].v_right == 0.6);
  FeatureFrame frame;
  TracksReader tracks = dataset.openTracks();
  REQUIRE(tracks.next(frame));
  CHECK(frame.features[0].feature_id == 3);
  CHECK(dataset.openGroundtruth().readAll()[0].T.p == Vec3(1, 2, 3));
  CHECK(dataset.openGps().readAll().size() == 1);
  CHECK(dataset.openXiTruth().readAll()[0].xi(XiIndex::Y_r) == -0.28);
  CHECK(dataset.openImages().readAll()[0].filename == "1000.png");
}

TEST_CASE("DatasetWriter creates only the optional files that were used", "[dataset]") {
  TempDir dir;
  {
    DatasetWriter out(dir.path());
    out.imu().write(ImuSample{1, Vec3::Zero(), Vec3::Zero()});
    out.wheels().write(WheelSample{1, 0, 0});
    out.gps().write(GpsSample{1, Vec3::Zero()});
    out.close();
  }
  const Dataset dataset(dir.path());
  CHECK(dataset.has(DatasetFile::kGps));
  CHECK_FALSE(dataset.has(DatasetFile::kGroundtruth));
  CHECK_FALSE(dataset.has(DatasetFile::kImages));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "cam0"));
}
