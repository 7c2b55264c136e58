#pragma once
/// The sensor files of an ASL/EuRoC-style dataset (DESIGN.md section 10,
/// docs/dataset_format.md), one Format each for StampedCsvReader/Writer:
///
///   imu0/data.csv          #timestamp [ns],w_x [rad s^-1],w_y,w_z,a_x [m s^-2],a_y,a_z   (frame I)
///   wheel0/data.csv        #timestamp [ns],v_left [m s^-1],v_right [m s^-1]
///   cam0/data.csv          #timestamp [ns],filename          (relative to cam0/data/)
///   groundtruth/data.csv   #timestamp [ns],p_x [m],p_y,p_z,q_w,q_x,q_y,q_z   (T_G_O)
///   gps0/data.csv          #timestamp [ns],p_x [m],p_y,p_z   (p_G_O)
///
/// IMU and wheel files are streamed with next(); the small ones may use readAll().
#include "core/csv_reader.h"
#include "core/csv_writer.h"
#include "core/sensor_data.h"
#include "core/stamped_csv.h"

namespace skidvio {

struct ImuCsvFormat {
  using Sample = ImuSample;
  static const CsvLayout& layout();
  static ImuSample parse(const CsvRow& row);
  static void format(const ImuSample& s, CsvWriter& out);
};

struct WheelCsvFormat {
  using Sample = WheelSample;
  static const CsvLayout& layout();
  static WheelSample parse(const CsvRow& row);
  static void format(const WheelSample& s, CsvWriter& out);
};

struct ImageListCsvFormat {
  using Sample = ImageEntry;
  static const CsvLayout& layout();
  static ImageEntry parse(const CsvRow& row);
  static void format(const ImageEntry& s, CsvWriter& out);
};

/// Ground-truth pose T_G_O of the robot base; quaternion normalized on read.
struct GroundtruthCsvFormat {
  using Sample = StampedPose;
  static const CsvLayout& layout();
  static StampedPose parse(const CsvRow& row);
  static void format(const StampedPose& s, CsvWriter& out);
};

struct GpsCsvFormat {
  using Sample = GpsSample;
  static const CsvLayout& layout();
  static GpsSample parse(const CsvRow& row);
  static void format(const GpsSample& s, CsvWriter& out);
};

using ImuReader = StampedCsvReader<ImuCsvFormat>;
using ImuWriter = StampedCsvWriter<ImuCsvFormat>;
using WheelReader = StampedCsvReader<WheelCsvFormat>;
using WheelWriter = StampedCsvWriter<WheelCsvFormat>;
using ImageListReader = StampedCsvReader<ImageListCsvFormat>;
using ImageListWriter = StampedCsvWriter<ImageListCsvFormat>;
using GroundtruthReader = StampedCsvReader<GroundtruthCsvFormat>;
using GroundtruthWriter = StampedCsvWriter<GroundtruthCsvFormat>;
using GpsReader = StampedCsvReader<GpsCsvFormat>;
using GpsWriter = StampedCsvWriter<GpsCsvFormat>;

}  // namespace skidvio
