// FolderLock: one study per output folder at a time, released with its owner.
#include <catch2/catch.hpp>

#include <optional>

#include "core/error.h"
#include "support/temp_dir.h"
#include "tools/run/folder_lock.h"

using namespace skidvio;

TEST_CASE("folder lock: a second holder is refused naming the folder, and the lock is released", "[tools][study]") {
  const test::TempDir dir;
  const std::filesystem::path out = dir.path() / "study";
  std::optional<FolderLock> first;
  first.emplace(out);
  CHECK(std::filesystem::is_directory(out));
  try {
    FolderLock second(out);
    FAIL("the second lock was granted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains(out.string()) && Catch::Contains("another study is writing"));
  }
  first.reset();
  CHECK_NOTHROW(FolderLock(out));
}
