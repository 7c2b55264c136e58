#include "core/sensor_files.h"

#include <filesystem>

#include "core/pose_fields.h"

namespace skidvio {

// ----------------------------------------------------------------- imu0

const CsvLayout& ImuCsvFormat::layout() {
  static const CsvLayout kLayout{
      "#timestamp [ns],w_x [rad s^-1],w_y [rad s^-1],w_z [rad s^-1],a_x [m s^-2],a_y [m s^-2],a_z [m s^-2]", {7}};
  return kLayout;
}

ImuSample ImuCsvFormat::parse(const CsvRow& row) {
  ImuSample s;
  s.t_ns = row.timestampNs(0);
  s.w_m = Vec3(row.real(1, "w_x"), row.real(2, "w_y"), row.real(3, "w_z"));
  s.a_m = Vec3(row.real(4, "a_x"), row.real(5, "a_y"), row.real(6, "a_z"));
  return s;
}

void ImuCsvFormat::format(const ImuSample& s, CsvWriter& out) {
  out.addInt(s.t_ns);
  for (int k = 0; k < 3; ++k) out.addReal(s.w_m(k));
  for (int k = 0; k < 3; ++k) out.addReal(s.a_m(k));
}

// --------------------------------------------------------------- wheel0

const CsvLayout& WheelCsvFormat::layout() {
  static const CsvLayout kLayout{"#timestamp [ns],v_left [m s^-1],v_right [m s^-1]", {3}};
  return kLayout;
}

WheelSample WheelCsvFormat::parse(const CsvRow& row) {
  WheelSample s;
  s.t_ns = row.timestampNs(0);
  s.v_left = row.real(1, "v_left");
  s.v_right = row.real(2, "v_right");
  return s;
}

void WheelCsvFormat::format(const WheelSample& s, CsvWriter& out) {
  out.addInt(s.t_ns).addReal(s.v_left).addReal(s.v_right);
}

// ------------------------------------------------------------ cam0 list

const CsvLayout& ImageListCsvFormat::layout() {
  static const CsvLayout kLayout{"#timestamp [ns],filename", {2}};
  return kLayout;
}

ImageEntry ImageListCsvFormat::parse(const CsvRow& row) {
  ImageEntry s;
  s.t_ns = row.timestampNs(0);
  s.filename = row.text(1, "filename");
  // Images live in cam0/data/: a name that is absolute or climbs out with
  // ".." would open files elsewhere on the machine.
  const std::filesystem::path name(s.filename);
  bool climbs = name.is_absolute();
  for (const std::filesystem::path& part : name) climbs = climbs || part == "..";
  if (climbs)
    row.fail("filename '" + s.filename + "' leaves cam0/data/ (absolute or with '..'); give a name inside it");
  return s;
}

void ImageListCsvFormat::format(const ImageEntry& s, CsvWriter& out) { out.addInt(s.t_ns).addText(s.filename); }

// ---------------------------------------------------------- groundtruth

const CsvLayout& GroundtruthCsvFormat::layout() {
  static const CsvLayout kLayout{"#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z", {8}};
  return kLayout;
}

StampedPose GroundtruthCsvFormat::parse(const CsvRow& row) {
  StampedPose s;
  s.t_ns = row.timestampNs(0);
  s.T = parsePoseFields(row, 1, QuatOrder::kWxyz);
  return s;
}

void GroundtruthCsvFormat::format(const StampedPose& s, CsvWriter& out) {
  out.addInt(s.t_ns);
  addPoseFields(out, s.T, QuatOrder::kWxyz);
}

// ----------------------------------------------------------------- gps0

const CsvLayout& GpsCsvFormat::layout() {
  static const CsvLayout kLayout{"#timestamp [ns],p_x [m],p_y [m],p_z [m]", {4}};
  return kLayout;
}

GpsSample GpsCsvFormat::parse(const CsvRow& row) {
  GpsSample s;
  s.t_ns = row.timestampNs(0);
  s.p_G = Vec3(row.real(1, "p_x"), row.real(2, "p_y"), row.real(3, "p_z"));
  return s;
}

void GpsCsvFormat::format(const GpsSample& s, CsvWriter& out) {
  out.addInt(s.t_ns).addReal(s.p_G.x()).addReal(s.p_G.y()).addReal(s.p_G.z());
}

}  // namespace skidvio
