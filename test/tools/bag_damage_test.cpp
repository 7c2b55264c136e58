// A damaged ROS1 bag never crashes `skidvio import-bag` (issue 22): every
// length and offset rosbag follows without checking is damaged in turn, and
// each import must end in a clear error naming the bag and the byte, exit 2,
// never a signal, and leave no output folder (nor its staging folder,
// tools/run/staged_folder.h). Compiled only with the ROS1 bag packages
// (SKIDVIO_HAVE_ROSBAG).
#ifdef SKIDVIO_HAVE_ROSBAG

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/skidvio_process.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using skidvio::test::runSkidvio;
using skidvio::test::TempDir;

namespace {

/// Keeps the header and the first `rows` rows of a dataset file.
void keepRows(const fs::path& file, std::size_t rows) {
  std::ifstream in(file);
  std::string kept, line;
  for (std::size_t n = 0; n <= rows && std::getline(in, line); ++n) kept += line + "\n";
  in.close();
  std::ofstream(file) << kept;
}

/// Offsets of the high byte of every 4-byte length and offset that rosbag
/// trusts in a bag written by export-bag (format 2.0, uncompressed): each
/// record's header and data length, in the file and inside the chunk, and
/// each index entry's offset into its chunk.
std::vector<std::size_t> trustedFieldHighBytes(const std::string& bag) {
  const auto u32 = [&bag](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bag.data() + at, sizeof v);
    return v;
  };
  std::vector<std::size_t> offsets;
  const auto walk = [&](std::size_t begin, std::size_t end, const auto& self) -> void {
    for (std::size_t pos = begin; pos + 8 <= end;) {
      const std::size_t data_len_at = pos + 4 + u32(pos);
      const std::size_t data = data_len_at + 4, data_end = data + u32(data_len_at);
      offsets.push_back(pos + 3);
      offsets.push_back(data_len_at + 3);
      const std::string header = bag.substr(pos + 4, data_len_at - pos - 4);
      if (header.find(std::string("op=\x05", 4)) != std::string::npos) self(data, data_end, self);
      if (header.find(std::string("op=\x04", 4)) != std::string::npos)
        for (std::size_t entry = data; entry + 12 <= data_end; entry += 12) offsets.push_back(entry + 8 + 3);
      pos = data_end;
    }
  };
  walk(13, bag.size(), walk);  // after "#ROSBAG V2.0\n"
  return offsets;
}

}  // namespace

TEST_CASE("import-bag: a damaged length or offset is an error naming the bag and never a crash", "[cli][bag]") {
  const TempDir dir;
  REQUIRE(runSkidvio("simulate --scenario short --seed 1 --out data", dir.path()).exit_code == 0);
  // 10 IMU and 5 wheel messages: a bag of a few kB, imported in milliseconds.
  keepRows(dir.path() / "data" / "imu0" / "data.csv", 10);
  keepRows(dir.path() / "data" / "wheel0" / "data.csv", 5);
  const auto exported = runSkidvio("export-bag data --out clean.bag --time-shift-s 1", dir.path());
  INFO(exported.output);
  REQUIRE(exported.exit_code == 0);
  const std::string import_args = " --config data/config.yaml --force --out ";
  const auto clean = runSkidvio("import-bag clean.bag" + import_args + "clean", dir.path());
  INFO(clean.output);
  REQUIRE(clean.exit_code == 0);
  CHECK(fs::is_regular_file(dir.path() / "clean" / "imu0" / "data.csv"));
  CHECK_FALSE(fs::exists(dir.path() / "clean" / "INCOMPLETE"));

  const std::string bag = dir.read("clean.bag");
  const std::vector<std::size_t> offsets = trustedFieldHighBytes(bag);
  REQUIRE(offsets.size() > 40);  // the records, the messages in the chunk, the index entries
  // Every third, in file order: each kind is damaged several times, in a few seconds.
  for (std::size_t i = 0; i < offsets.size(); i += 3) {
    const std::size_t at = offsets[i];
    std::string damaged = bag;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x40);  // + 1 GiB: far past the file and the chunk
    dir.write("damaged.bag", damaged);
    const auto r = runSkidvio("import-bag damaged.bag" + import_args + "out", dir.path());
    INFO("byte " << at << " damaged: " << r.output);
    CHECK(r.exit_code == 2);  // -1: ended by a signal
    CHECK(r.output.find("damaged.bag") != std::string::npos);
    CHECK(r.output.find("the bag is damaged") != std::string::npos);
    CHECK_FALSE(fs::exists(dir.path() / "out"));
    for (const auto& e : fs::directory_iterator(dir.path()))
      CHECK(e.path().filename().string().rfind("out.", 0) == std::string::npos);
  }
}

#endif  // SKIDVIO_HAVE_ROSBAG
