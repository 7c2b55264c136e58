// A folder written whole or not at all (tools/run/staged_folder.h): commit
// replaces an earlier folder entirely, an uncommitted one leaves it as it was.
#include "tools/run/staged_folder.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using skidvio::StagedFolder;
using skidvio::test::TempDir;

namespace {

/// The entries of folder, by name.
std::vector<std::string> entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("staged folder: commit replaces the earlier folder with exactly the new files", "[cli]") {
  const TempDir dir;
  dir.write("out/cam0/data/1.png", "old image");
  dir.write("out/imu0/data.csv", "old imu");
  {
    StagedFolder staged(dir.path() / "out", "partial\n");
    CHECK(fs::is_regular_file(staged.path() / "INCOMPLETE"));
    CHECK(staged.path().parent_path() == fs::canonical(dir.path()));
    CHECK(dir.read("out/imu0/data.csv") == "old imu");  // untouched until commit
    dir.write((fs::relative(staged.path(), dir.path()) / "imu0" / "data.csv").string(), "new imu");
    staged.commit();
  }
  CHECK(dir.read("out/imu0/data.csv") == "new imu");
  CHECK_FALSE(fs::exists(dir.path() / "out" / "cam0"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "INCOMPLETE"));
  CHECK(entries(dir.path()) == std::vector<std::string>{"out"});  // nothing staged or set aside is left
}

TEST_CASE("staged folder: without commit the earlier folder stays and the staging folder goes", "[cli]") {
  const TempDir dir;
  dir.write("out/imu0/data.csv", "old imu");
  try {
    StagedFolder staged(dir.path() / "out/", "partial\n");  // a trailing separator names the same folder
    dir.write((fs::relative(staged.path(), dir.path()) / "imu0" / "data.csv").string(), "half");
    throw std::runtime_error("the writer failed");
  } catch (const std::runtime_error&) {
  }
  CHECK(dir.read("out/imu0/data.csv") == "old imu");
  CHECK(entries(dir.path()) == std::vector<std::string>{"out"});
  // A new folder: created only by commit.
  { StagedFolder never(dir.path() / "new", "partial\n"); }
  CHECK_FALSE(fs::exists(dir.path() / "new"));
}

TEST_CASE("staged folder: a link is replaced at its target and stays a link, a file is refused", "[cli]") {
  const TempDir dir;
  dir.write("real/out/old.txt", "old");
  fs::create_directory_symlink(dir.path() / "real" / "out", dir.path() / "link");
  {
    StagedFolder staged(dir.path() / "link", "partial\n");
    CHECK(staged.path().parent_path() == fs::canonical(dir.path() / "real"));
    dir.write((fs::relative(staged.path(), dir.path()) / "new.txt").string(), "new");
    staged.commit();
  }
  CHECK(fs::is_symlink(dir.path() / "link"));
  CHECK(entries(dir.path() / "link") == std::vector<std::string>{"new.txt"});
  dir.write("file", "x");
  CHECK_THROWS_AS(StagedFolder(dir.path() / "file", "partial\n"), skidvio::InputError);
}
